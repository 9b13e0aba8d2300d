// Playback on time(): whole seconds, so the animation moves in jumps once a second.
#include <ctime>
static std::time_t last = std::time(nullptr);

void Idle() {
    const std::time_t now = std::time(nullptr);
    double dt = double(now - last);
    last = now;
    if (dt > 0.1) dt = 0.1;
    animation_time += float(dt);
    const float end_time = keyframes.back().time;
    if (animation_time >= end_time) animation_time = std::fmod(animation_time, end_time);
    glutPostRedisplay();
}
