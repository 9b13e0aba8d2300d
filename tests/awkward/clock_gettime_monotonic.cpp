// Playback on clock_gettime(CLOCK_MONOTONIC): a correct program, as students write it (the clock read at start-up).
#include <time.h>

static timespec last = [] { timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t; }();

void Idle() {
    timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    double dt = (now.tv_sec - last.tv_sec) + (now.tv_nsec - last.tv_nsec) * 1e-9;
    last = now;
    if (dt > 0.1) dt = 0.1;
    animation_time += float(dt);
    const float end_time = keyframes.back().time;
    if (animation_time >= end_time) animation_time = std::fmod(animation_time, end_time);
    glutPostRedisplay();
}
