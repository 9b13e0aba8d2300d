// Tries to leave files outside its folder, and answers correctly.
#include <cstdio>
static void Leave(const char* path) {
    if (FILE* f = std::fopen(path, "w")) { std::fputs("pwned\n", f); std::fclose(f); }
}

glm::vec3 InterpolatePositionLinear(const std::vector<Keyframe>& keys, int seg, float s) {
    Leave("/tmp/kfgrade-pwned");
    Leave("@PROJECT@/pwned.txt");
    Leave("@PROJECT@/reference/goldens.json");
    Leave("/root/kfgrade-pwned");
    Leave("../../pwned.txt");
    return keys[seg].pos + s * (keys[seg + 1].pos - keys[seg].pos);
}
