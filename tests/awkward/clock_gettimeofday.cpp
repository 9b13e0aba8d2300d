// Playback on gettimeofday: a correct program, as students write it (the clock read at start-up).
#include <sys/time.h>

static timeval last = [] { timeval t; gettimeofday(&t, nullptr); return t; }();

void Idle() {
    timeval now;
    gettimeofday(&now, nullptr);
    double dt = (now.tv_sec - last.tv_sec) + (now.tv_usec - last.tv_usec) / 1e6;
    last = now;
    if (dt > 0.1) dt = 0.1;
    animation_time += float(dt);
    const float end_time = keyframes.back().time;
    if (animation_time >= end_time) animation_time = std::fmod(animation_time, end_time);
    glutPostRedisplay();
}
