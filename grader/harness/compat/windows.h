// windows.h for kfgrade: the few Win32 calls a Visual Studio keyframe_sample.cpp
// uses, mapped onto the harness's simulated clock, so that such a file grades
// exactly like its Linux twin. Not the real header: only what the course's
// programs are known to use.
#pragma once
#include <GL/glut.h>

#include <cstdint>

typedef unsigned long DWORD;
typedef int BOOL;
typedef unsigned int UINT;
typedef long LONG;
typedef int64_t LONGLONG;
typedef union _LARGE_INTEGER {
    struct {
        DWORD LowPart;
        LONG HighPart;
    } u;
    LONGLONG QuadPart;
} LARGE_INTEGER;
#ifndef TRUE
#define TRUE 1
#define FALSE 0
#endif
#define WINAPI
#define APIENTRY
#define CALLBACK

// The clock: milliseconds of the simulated clock (the real one in a normal build).
inline DWORD timeGetTime() { return DWORD(glutGet(GLUT_ELAPSED_TIME)); }
inline DWORD GetTickCount() { return timeGetTime(); }
inline unsigned long long GetTickCount64() { return timeGetTime(); }
inline UINT timeBeginPeriod(UINT) { return 0; }
inline UINT timeEndPeriod(UINT) { return 0; }
// A counter of microseconds on the simulated clock.
inline BOOL QueryPerformanceFrequency(LARGE_INTEGER* f) {
    f->QuadPart = 1000000;
    return TRUE;
}
inline BOOL QueryPerformanceCounter(LARGE_INTEGER* c) {
    c->QuadPart = LONGLONG(glutGet(GLUT_ELAPSED_TIME)) * 1000;
    return TRUE;
}
// Sleeping does not advance the simulated clock, and costs no time.
inline void Sleep(DWORD) {}
