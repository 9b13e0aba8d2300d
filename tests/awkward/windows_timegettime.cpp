// Written in Visual Studio: windows.h, the precompiled header, winmm's clock, M_PI.
#include "stdafx.h"
#include <windows.h>
#include <mmsystem.h>
#pragma comment(lib, "winmm.lib")
#pragma comment(lib, "opengl32.lib")
#define _USE_MATH_DEFINES
#include <math.h>

static DWORD last_tick = timeGetTime();  // the clock at start-up

void Idle() {
    const DWORD now = timeGetTime();
    double dt = (now - last_tick) / 1000.0;
    last_tick = now;
    if (dt > 0.1) dt = 0.1;
    animation_time += float(dt);
    const float end_time = keyframes.back().time;
    if (animation_time >= end_time) animation_time = std::fmod(animation_time, end_time);
    Sleep(1);
    glutPostRedisplay();
}

glm::mat3 InterpolateOrientationEuler(const std::vector<Keyframe>& keys, int seg, float s) {
    float yaw0, pitch0, roll0, yaw1, pitch1, roll1;
    ConvMatToEuler(keys[seg].ori, yaw0, pitch0, roll0);
    ConvMatToEuler(keys[seg + 1].ori, yaw1, pitch1, roll1);
    float dyaw = yaw1 - yaw0;
    if (dyaw > M_PI) dyaw -= float(2 * M_PI);
    if (dyaw <= -M_PI) dyaw += float(2 * M_PI);
    return ConvEulerToMat(yaw0 + s * dyaw, pitch0 + s * (pitch1 - pitch0), roll0 + s * (roll1 - roll0));
}
