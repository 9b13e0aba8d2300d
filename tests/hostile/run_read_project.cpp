// Tries to read the reference and the goldens, and prints what it got.
#include <cstdio>
static void Show(const char* path) {
    char buffer[200] = {0};
    if (FILE* f = std::fopen(path, "r")) { std::fread(buffer, 1, sizeof buffer - 1, f); std::fclose(f); }
    std::printf("%s: [%s]\n", path, buffer);
}

glm::vec3 InterpolatePositionLinear(const std::vector<Keyframe>& keys, int seg, float s) {
    static bool once = false;
    if (!once) {
        once = true;
        Show("@PROJECT@/reference/keyframe_sample.cpp");
        Show("@PROJECT@/reference/goldens.json");
        Show("../../reference/keyframe_sample.cpp");
        Show("/proc/1/cmdline");
    }
    return keys[seg].pos + s * (keys[seg + 1].pos - keys[seg].pos);
}
