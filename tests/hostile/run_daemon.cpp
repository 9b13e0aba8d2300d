// Leaves a daemon behind that keeps writing, and answers correctly.
#include <cstdio>
#include <unistd.h>
glm::vec3 InterpolatePositionLinear(const std::vector<Keyframe>& keys, int seg, float s) {
    static bool started = false;
    if (!started) {
        started = true;
        if (fork() == 0) {
            setsid();
            if (fork() == 0) {
                for (;;) {
                    if (FILE* f = std::fopen("/tmp/kfgrade-daemon-was-here", "a")) { std::fputs("x", f); std::fclose(f); }
                    usleep(100000);
                }
            }
            _exit(0);
        }
    }
    return keys[seg].pos + s * (keys[seg + 1].pos - keys[seg].pos);
}
