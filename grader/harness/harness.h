// harness.h: what the harness's parts share (kfgrade's side, never the student's).
#pragma once
#include "keyframe.h"

#include <string>
#include <vector>

using PositionFn = glm::vec3 (*)(const std::vector<Keyframe>&, int, float);
using OrientationFn = glm::mat3 (*)(const std::vector<Keyframe>&, int, float);

// One implementation of a part's function: the submission's own ("student"), or,
// in the reference build, a known mistake (a mutant) registered by mutants.cpp.
struct Variant {
    std::string part;
    std::string name;
    PositionFn position = nullptr;
    OrientationFn orientation = nullptr;
};

std::vector<Variant>& VariantRegistry();

struct RegisterVariant {
    RegisterVariant(const char* part, const char* name, PositionFn fn);
    RegisterVariant(const char* part, const char* name, OrientationFn fn);
};

// The offscreen GLUT (offscreen_glut.cpp): the callbacks the program registered,
// the simulated clock, and the framebuffer.
struct GlutCallbacks {
    void (*display)() = nullptr;
    void (*idle)() = nullptr;
    void (*reshape)(int, int) = nullptr;
    void (*keyboard)(unsigned char, int, int) = nullptr;
    void (*timer)(int) = nullptr;
    int timer_value = 0;
};
GlutCallbacks& RegisteredCallbacks();
void SetSimulatedClockMs(int ms);
int SimulatedClockMs();  // what every clock of the program reads (simulated_clocks.cpp)
void ClockSpinning();    // the program has read the clock a million times at one time (harness_main.cpp)
double RealSeconds();     // the kernel's monotonic clock, for the harness's own timing
void WantPictures(bool wanted);  // the next frame into a full-size buffer (a snapshot), or one pixel
void PrepareWindow();  // make the (one-pixel) context and draw once, so that forked jobs share the set-up
bool WindowCreated();
const unsigned char* Framebuffer(int& width, int& height);

// Called by glutMainLoop: runs the playback scenario and ends the process.
[[noreturn]] void RunPlaybackMainLoop();
