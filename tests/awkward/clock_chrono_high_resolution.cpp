// Playback on std::chrono::high_resolution_clock: a correct program, as students write it (the clock read at start-up).
#include <chrono>

static std::chrono::high_resolution_clock::time_point last = std::chrono::high_resolution_clock::now();

void Idle() {
    auto now = std::chrono::high_resolution_clock::now();
    double dt = std::chrono::duration_cast<std::chrono::microseconds>(now - last).count() / 1e6;
    last = now;
    if (dt > 0.1) dt = 0.1;
    animation_time += float(dt);
    const float end_time = keyframes.back().time;
    if (animation_time >= end_time) animation_time = std::fmod(animation_time, end_time);
    glutPostRedisplay();
}
