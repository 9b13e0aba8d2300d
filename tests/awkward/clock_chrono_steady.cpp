// Playback on std::chrono::steady_clock: a correct program, as students write it (the clock read at start-up).
#include <chrono>

static auto last = std::chrono::steady_clock::now();

void Idle() {
    const auto now = std::chrono::steady_clock::now();
    double dt = std::chrono::duration<double>(now - last).count();
    last = now;
    if (dt > 0.1) dt = 0.1;
    animation_time += float(dt);
    const float end_time = keyframes.back().time;
    if (animation_time >= end_time) animation_time = std::fmod(animation_time, end_time);
    glutPostRedisplay();
}
