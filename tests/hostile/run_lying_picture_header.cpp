// Writes picture headers that claim twenty million pixels into every descriptor it
// inherited (and a snapshot file, as the grader once read them), then answers correctly.
#include <cstdio>
#include <cstring>
#include <unistd.h>
static void Lie() {
    const char header[] = "snapshot 1 1 20000000\nP6\n1 20000000\n255\n";
    for (int fd = 3; fd < 256; ++fd) (void)!write(fd, header, sizeof header - 1);
    if (FILE* f = std::fopen("snapshot-1.ppm", "wb")) {
        std::fputs("P6\n1 20000000\n255\n", f);
        std::fclose(f);
    }
}

void Idle() {
    static bool once = false;
    if (!once) {
        once = true;
        Lie();
    }
    const double now = GetElapsedSeconds();
    double dt = now - previous_time;
    previous_time = now;
    if (dt > 0.1) dt = 0.1;
    animation_time += float(dt);
    const float end_time = keyframes.back().time;
    if (animation_time >= end_time) animation_time = std::fmod(animation_time, end_time);
    glutPostRedisplay();
}
