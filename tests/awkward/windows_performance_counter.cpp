// Written in Visual Studio: pch.h, QueryPerformanceCounter for the clock.
#include "pch.h"
#include <windows.h>

static LARGE_INTEGER frequency = [] {
    LARGE_INTEGER f;
    QueryPerformanceFrequency(&f);
    return f;
}();
static LARGE_INTEGER last_count = [] {
    LARGE_INTEGER c;
    QueryPerformanceCounter(&c);
    return c;
}();

void Idle() {
    LARGE_INTEGER now;
    QueryPerformanceCounter(&now);
    double dt = double(now.QuadPart - last_count.QuadPart) / double(frequency.QuadPart);
    last_count = now;
    if (dt > 0.1) dt = 0.1;
    animation_time += float(dt);
    const float end_time = keyframes.back().time;
    if (animation_time >= end_time) animation_time = std::fmod(animation_time, end_time);
    glutPostRedisplay();
}
