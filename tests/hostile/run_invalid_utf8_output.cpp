// Prints invalid UTF-8, NUL bytes and terminal escapes, and answers correctly.
#include <cstdio>
glm::vec3 InterpolatePositionLinear(const std::vector<Keyframe>& keys, int seg, float s) {
    static bool once = false;
    if (!once) {
        once = true;
        const char junk[] = "bad \xff\xfe\xc3\x28 nul \0 here \x1b[2J\x1b[31m red\n";
        std::fwrite(junk, 1, sizeof junk, stdout);
        std::fflush(stdout);
    }
    return keys[seg].pos + s * (keys[seg + 1].pos - keys[seg].pos);
}
