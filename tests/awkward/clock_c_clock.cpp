// Playback on the C library's clock(): a correct program, as students write it (the clock read at start-up).
#include <ctime>

static std::clock_t last = std::clock();

void Idle() {
    const std::clock_t now = std::clock();
    double dt = double(now - last) / CLOCKS_PER_SEC;
    last = now;
    if (dt > 0.1) dt = 0.1;
    animation_time += float(dt);
    const float end_time = keyframes.back().time;
    if (animation_time >= end_time) animation_time = std::fmod(animation_time, end_time);
    glutPostRedisplay();
}
