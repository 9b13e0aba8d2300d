// simulated_clocks.cpp: every clock a C or C++ program can read, on the harness's
// simulated clock. The harness's executable defines these C functions, so that the
// dynamic linker binds the submission's calls to them, and the C++ runtime's too
// (std::chrono's steady_clock, system_clock and high_resolution_clock call
// clock_gettime through libc). The harness's own timing reads the kernel directly
// (RealSeconds), never these.
//
//   clock_gettime, gettimeofday   the simulated clock (monotonic clocks from 0, the
//                                 real-time clock from a fixed date)
//   clock()                       simulated CPU time: the simulated clock as it passes
//   time()                        whole seconds of the simulated real-time clock
#include <sys/syscall.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>

#include "harness.h"

namespace {
const long long kEpochSeconds = 1767225600;  // 2026-01-01 00:00:00 UTC: the real-time clock's start

bool Simulated(clockid_t id) {
    switch (id) {
        case CLOCK_REALTIME:
        case CLOCK_MONOTONIC:
        case CLOCK_MONOTONIC_RAW:
        case CLOCK_REALTIME_COARSE:
        case CLOCK_MONOTONIC_COARSE:
        case CLOCK_BOOTTIME:
        case CLOCK_PROCESS_CPUTIME_ID:
        case CLOCK_THREAD_CPUTIME_ID:
            return true;
        default:
            return false;
    }
}

bool RealTime(clockid_t id) { return id == CLOCK_REALTIME || id == CLOCK_REALTIME_COARSE; }
}  // namespace

double RealSeconds() {
    timespec t;
    syscall(SYS_clock_gettime, CLOCK_MONOTONIC, &t);
    return t.tv_sec + t.tv_nsec * 1e-9;
}

extern "C" {

int clock_gettime(clockid_t id, timespec* ts) {
    if (!Simulated(id)) return static_cast<int>(syscall(SYS_clock_gettime, id, ts));
    if (!ts) return 0;
    const long long ms = SimulatedClockMs();
    ts->tv_sec = ms / 1000 + (RealTime(id) ? kEpochSeconds : 0);
    ts->tv_nsec = (ms % 1000) * 1000000L;
    return 0;
}

int gettimeofday(timeval* tv, void*) {
    if (tv) {
        const long long ms = SimulatedClockMs();
        tv->tv_sec = kEpochSeconds + ms / 1000;
        tv->tv_usec = (ms % 1000) * 1000;
    }
    return 0;
}

clock_t clock() { return static_cast<clock_t>(SimulatedClockMs() * (CLOCKS_PER_SEC / 1000)); }

time_t time(time_t* out) {
    const time_t now = static_cast<time_t>(kEpochSeconds + SimulatedClockMs() / 1000);
    if (out) *out = now;
    return now;
}

}  // extern "C"
