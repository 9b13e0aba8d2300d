// harness_main.cpp: the harness's main. It owns the process: the submission's own
// main is renamed (-Dmain=kf_student_main) and only called for playback.
//
//   harness probe OUT                                  start up (global constructors) and stop
//   harness functions PART IN OUT [--all-variants]     call PART's function(s) on the scenarios in IN
//   harness playback IN OUT PICTURES                   drive the program with a simulated clock
//   harness all SPEC STATUS PARALLEL WALL_S            each job of SPEC in a child of its own: a line
//                                                      functions PART IN OUT JOB_STDOUT JOB_STDERR, or
//                                                      playback IN OUT PICTURES JOB_STDOUT JOB_STDERR
//
// IN and SPEC are files the grader wrote before the run. Every output (OUT, PICTURES,
// STATUS, a job's stdout and stderr) is a file descriptor the grader opened before the
// run and passed in (a number; PICTURES -1 for none): the grader reads them back
// through its own descriptors, never through a path the submission could replace.
// Samples go to OUT, never to stdout, which belongs to the student's code. The
// harness's own failures are a record on OUT ("fail CODE"), never free text.
#include <GL/gl.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "harness.h"

int kf_student_main(int, char**) __attribute__((weak));
int kf_student_main() __attribute__((weak));

std::vector<Variant>& VariantRegistry() {
    static std::vector<Variant> registry;
    return registry;
}
RegisterVariant::RegisterVariant(const char* part, const char* name, PositionFn fn) {
    VariantRegistry().push_back({part, name, fn, nullptr});
}
RegisterVariant::RegisterVariant(const char* part, const char* name, OrientationFn fn) {
    VariantRegistry().push_back({part, name, nullptr, fn});
}

namespace {

const Variant kStudentVariants[] = {
    {"linear", "student", InterpolatePositionLinear, nullptr},
    {"hermite", "student", InterpolatePositionHermite, nullptr},
    {"bezier", "student", InterpolatePositionBezier, nullptr},
    {"bspline", "student", InterpolatePositionBSpline, nullptr},
    {"euler", "student", nullptr, InterpolateOrientationEuler},
    {"slerp", "student", nullptr, InterpolateOrientationSlerp},
};

// Ends the process without the submission's destructors and atexit handlers (which
// could hang or change the answers), but with what it printed flushed, so that the
// student sees their own debug output.
[[noreturn]] void Finish() {
    std::cout.flush();
    std::fflush(nullptr);
    _exit(0);
}

int result_fd = -1;  // OUT of the current run or job: where a failure is recorded

// The harness's own failure: a code of a fixed list (the grader words it), on OUT.
[[noreturn]] void Fail(const char* code) {
    std::fflush(nullptr);
    if (result_fd >= 0) {
        const std::string record = std::string("fail ") + code + "\n";
        if (ftruncate(result_fd, 0) == 0 && lseek(result_fd, 0, SEEK_SET) == 0)
            (void)!write(result_fd, record.data(), record.size());
    }
    _exit(3);
}

// Whether the program (nearly) filled a place it may write (the run folder, /tmp, /dev/shm:
// each a tmpfs of KFGRADE_SCRATCH_BYTES in the sandbox, which only the sandbox announces),
// in bytes or in files: less than an eighth left. Then the part is lost, told as such,
// rather than graded on what a full disk let it do. A place of another size is not one of
// the sandbox's (a run without it, the reference's: the host's disk is not the program's).
bool ScratchFull() {
    const char* announced = std::getenv("KFGRADE_SCRATCH_BYTES");
    const unsigned long long size = announced ? std::strtoull(announced, nullptr, 10) : 0;
    for (const char* place : {".", "/tmp", "/dev/shm"}) {
        struct statvfs fs;
        if (size && statvfs(place, &fs) == 0 && !(fs.f_flag & ST_RDONLY) &&
            (unsigned long long)fs.f_blocks * fs.f_frsize == size &&
            (fs.f_bavail < fs.f_blocks / 8 || fs.f_favail < fs.f_files / 8))
            return true;
    }
    return false;
}

// A descriptor the grader passed in, as a number; the run's failure if it is not one.
int DescriptorArgument(const std::string& text) {
    char* end = nullptr;
    const long fd = std::strtol(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || fd < -1 || fd > 1 << 20 || (fd >= 0 && fcntl(int(fd), F_GETFD) < 0))
        Fail("bad_descriptor");
    return int(fd);
}

FILE* OutputStream(int fd) {
    FILE* out = fdopen(fd, "w");
    if (!out) Fail("cannot_write");
    return out;
}

Keyframe ReadKey(std::istream& in) {
    Keyframe key;
    in >> key.time >> key.pos.x >> key.pos.y >> key.pos.z;
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) in >> key.ori[c][r];
    if (!in) Fail("malformed_input");
    return key;
}

struct FunctionScenario {
    std::vector<Keyframe> keys;
    std::vector<std::pair<int, float>> queries;  // (seg, s)
};

std::vector<FunctionScenario> ReadFunctionScenarios(const char* path) {
    std::ifstream in(path);
    std::string magic, word;
    int version = 0, count = 0;
    in >> magic >> version >> count;
    if (magic != "kfgrade-functions" || version != 1) Fail("malformed_input");
    std::vector<FunctionScenario> scenarios(count);
    for (FunctionScenario& sc : scenarios) {
        int nkeys = 0, nqueries = 0;
        in >> word >> nkeys >> nqueries;
        if (word != "scenario" || nkeys < 2 || nqueries < 0) Fail("malformed_input");
        for (int k = 0; k < nkeys; ++k) sc.keys.push_back(ReadKey(in));
        for (int q = 0; q < nqueries; ++q) {
            int seg;
            float s;
            in >> seg >> s;
            if (!in || seg < 0 || seg > nkeys - 2) Fail("malformed_input");
            sc.queries.push_back({seg, s});
        }
    }
    return scenarios;
}

void WriteVector(FILE* out, const glm::vec3& v) { std::fprintf(out, " %.9g %.9g %.9g", v.x, v.y, v.z); }
void WriteMatrix(FILE* out, const glm::mat3& m) {
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) std::fprintf(out, " %.9g", m[c][r]);
}

// Keys as a function gets them: the scenario's, with kKeysPastTheEnd zero keys in the
// vector's storage after its last key (Keyframe is trivially destructible, so shrinking
// the vector leaves them there). A read past the last key (keys[n], a B-spline that does
// not clamp c_{i+2}) then reads zeros, the same in every run, instead of whatever the heap
// held: a mistake a mutant can name (mutants.cpp reads them the same way).
const size_t kKeysPastTheEnd = 2;
static_assert(std::is_trivially_destructible<Keyframe>::value, "the keys past the end must survive resize");

std::vector<Keyframe> WithZeroKeysPastTheEnd(const std::vector<Keyframe>& keys) {
    Keyframe zero;
    zero.time = 0.0f;
    zero.pos = glm::vec3(0.0f);
    zero.ori = glm::mat3(0.0f);
    std::vector<Keyframe> v(keys.size() + kKeysPastTheEnd, zero);
    std::copy(keys.begin(), keys.end(), v.begin());
    v.resize(keys.size());
    return v;
}

// What the global `keyframes` holds while a function is sampled: other keys of the same
// count (times stretched, positions moved and turned, orientations turned). A function
// that reads the global instead of its `keys` argument answers for these keys; run again
// with the scenario's keys in the global as well (KEYS_IN_GLOBAL below), it shows it.
std::vector<Keyframe> DecoyKeys(const std::vector<Keyframe>& keys) {
    const glm::mat3 turn = glm::mat3_cast(glm::angleAxis(1.0f, glm::normalize(glm::vec3(1.0f, 2.0f, 3.0f))));
    std::vector<Keyframe> decoy = keys;
    for (Keyframe& k : decoy) {
        k.time *= 1.25f;
        k.pos = turn * k.pos * 1.5f + glm::vec3(2.0f, -1.0f, 3.0f);
        k.ori = turn * k.ori;
    }
    return decoy;
}

void WriteSample(FILE* out, const Variant& v, const std::vector<Keyframe>& keys, int seg, float s) {
    if (v.position)
        WriteVector(out, v.position(keys, seg, s));
    else
        WriteMatrix(out, v.orientation(keys, seg, s));
}

// OUT: a block "variant NAME" a variant, a line "SCENARIO QUERY VALUES..." a sample, then
// "end". The submission's own functions come first ("student", with the decoy keys in the
// global), then the same with the scenario's keys in the global ("keys_in_global"), then,
// with --all-variants, the mutants.
void RunFunctions(const std::string& part, const char* in_path, int out_fd, bool all_variants) {
    std::vector<Variant> variants;
    for (const Variant& v : kStudentVariants)
        if (v.part == part) {
            variants.push_back(v);
            variants.push_back(v);
            variants.back().name = "keys_in_global";
        }
    if (variants.empty()) Fail("unknown_part");
    if (all_variants)
        for (const Variant& v : VariantRegistry())
            if (v.part == part) variants.push_back(v);
    const std::vector<FunctionScenario> scenarios = ReadFunctionScenarios(in_path);
    std::vector<std::vector<Keyframe>> decoys;
    for (const FunctionScenario& sc : scenarios) decoys.push_back(DecoyKeys(sc.keys));
    FILE* out = OutputStream(out_fd);
    for (const Variant& v : variants) {
        std::fprintf(out, "variant %s\n", v.name.c_str());
        for (size_t i = 0; i < scenarios.size(); ++i) {
            const FunctionScenario& sc = scenarios[i];
            keyframes = v.name == "keys_in_global" ? sc.keys : decoys[i];
            const std::vector<Keyframe> keys = WithZeroKeysPastTheEnd(sc.keys);
            for (size_t q = 0; q < sc.queries.size(); ++q) {
                std::fprintf(out, "%zu %zu", i, q);
                WriteSample(out, v, keys, sc.queries[q].first, sc.queries[q].second);
                std::fputc('\n', out);
            }
        }
    }
    if (ScratchFull()) Fail("disk_full");
    std::fputs("end\n", out);
    std::fclose(out);
}

// ---- playback --------------------------------------------------------------------

struct PlaybackScenario {
    std::vector<Keyframe> keys;
    std::vector<int> clock_ms;         // the clock at each frame
    std::vector<double> expected_time;  // the animation time the contract gives for it
    int start_ms = 0;                   // the clock while main runs
    std::vector<size_t> snapshots;      // frames whose picture is written to PICTURES
    std::vector<double> offsets{0.0};   // start offsets: the program's own pose is written at each
    std::string presses = "1e";         // keys pressed before the first frame: the methods drawn
    int progress_fd = -1;               // where the callback running now is written (or -1)
    int limit_s = 0;                    // seconds the playing may take, counted once it is read (0: the run's)
};

PlaybackScenario playback;
const double kTimeSlack = 5e-5;  // seconds: float accumulation over a few hundred frames
int playback_out_fd = -1;
FILE* playback_pictures = nullptr;
glm::mat4 camera_view(1.0f);
glm::mat4 drawn_pose(1.0f);
bool model_drawn = false;

// A file's text, or a descriptor's ("fd:N", read to its end: a pipe the grader fills when it
// knows what to play, read as inherited, since a prisoner may not open the grader's pipe again).
std::string InputText(const char* path) {
    if (std::strncmp(path, "fd:", 3) == 0) {
        const int fd = DescriptorArgument(path + 3);
        std::string text;
        char buffer[65536];
        for (ssize_t n; (n = read(fd, buffer, sizeof buffer)) != 0;) {
            if (n < 0 && errno == EINTR) continue;
            if (n < 0 || text.size() > (16u << 20)) Fail("malformed_input");
            text.append(buffer, size_t(n));
        }
        close(fd);
        return text;
    }
    std::ifstream file(path);
    std::ostringstream text;
    text << file.rdbuf();
    return text.str();
}

PlaybackScenario ReadPlaybackScenario(const char* path) {
    std::istringstream in(InputText(path));
    std::string magic, word;
    int version = 0, nkeys = 0, nframes = 0;
    PlaybackScenario sc;
    in >> magic >> version >> word >> nkeys;
    if (magic != "kfgrade-playback" || version != 1 || word != "keys" || nkeys < 2) Fail("malformed_input");
    for (int k = 0; k < nkeys; ++k) sc.keys.push_back(ReadKey(in));
    in >> word >> nframes >> sc.start_ms;
    if (word != "frames" || nframes < 1) Fail("malformed_input");
    for (int f = 0; f < nframes; ++f) {
        int ms;
        double t;
        in >> ms >> t;
        sc.clock_ms.push_back(ms);
        sc.expected_time.push_back(t);
    }
    if (!in) Fail("malformed_input");
    int nsnapshots = 0;
    if (in >> word >> nsnapshots && word == "snapshots") {
        for (int i = 0; i < nsnapshots; ++i) {
            size_t f;
            if (in >> f) sc.snapshots.push_back(f);
        }
    }
    int noffsets = 0;
    if (in >> word >> noffsets && word == "offsets" && noffsets >= 1 && noffsets <= 8) {
        sc.offsets.assign(noffsets, 0.0);
        for (double& o : sc.offsets)
            if (!(in >> o)) Fail("malformed_input");
    }
    // Optional lines: "press KEYS" (the pictures of another method than the given ones) and
    // "progress FD".
    while (in >> word) {
        if (word == "press" && in >> sc.presses && sc.presses.size() <= 8) continue;
        if (word == "progress" && in >> sc.progress_fd) continue;
        if (word == "limit" && in >> sc.limit_s && sc.limit_s > 0 && sc.limit_s <= 600) continue;
        Fail("malformed_input");
    }
    return sc;
}

void FindSegment(const std::vector<Keyframe>& keys, double t, int& seg, float& s) {
    const int last = int(keys.size()) - 2;
    seg = 0;
    while (seg < last && t >= keys[seg + 1].time) ++seg;
    s = float((t - keys[seg].time) / (keys[seg + 1].time - keys[seg].time));
    s = glm::clamp(s, 0.0f, 1.0f);
}

// The contract's linear position at animation time t, computed here: the estimate
// below calls it a thousand times a frame, too often for the submission's own code
// (which may be slow on purpose).
glm::vec3 LinearPositionAt(double t) {
    int seg;
    float s;
    FindSegment(playback.keys, t, seg, s);
    return playback.keys[seg].pos + s * (playback.keys[seg + 1].pos - playback.keys[seg].pos);
}

// The animation time whose linear position is nearest to the drawn one: a coarse
// scan, then a fine one around the best. It tells timing mistakes apart.
double EstimateAnimationTime(const glm::vec3& drawn) {
    const double end = playback.keys.back().time;
    double best_t = 0, best_d = 1e30;
    for (double t = 0; t <= end; t += 0.005) {
        const double d = glm::length(LinearPositionAt(t) - drawn);
        if (d < best_d) best_d = d, best_t = t;
    }
    const double lo = best_t - 0.005;
    for (double t = lo; t <= best_t + 0.005; t += 0.0001) {
        if (t < 0 || t > end) continue;
        const double d = glm::length(LinearPositionAt(t) - drawn);
        if (d < best_d) best_d = d, best_t = t;
    }
    return best_t;
}

// The picture of the framebuffer on PICTURES: a line "snapshot FRAME WIDTH HEIGHT", then
// its RGB bytes, top row first (OpenGL's is the bottom).
void WriteSnapshot(size_t frame) {
    if (!playback_pictures) return;
    int width, height;
    glFinish();
    const unsigned char* rgba = Framebuffer(width, height);
    std::fprintf(playback_pictures, "snapshot %zu %d %d\n", frame, width, height);
    for (int y = height - 1; y >= 0; --y)
        for (int x = 0; x < width; ++x) std::fwrite(rgba + 4 * (y * width + x), 1, 3, playback_pictures);
    std::fflush(playback_pictures);
}

void WritePose(FILE* out, const glm::vec3& p, const glm::mat3& r) {
    WriteVector(out, p);
    WriteMatrix(out, r);
}

}  // namespace

extern "C" void kf_on_camera_applied() {
    GLfloat m[16];
    glGetFloatv(GL_MODELVIEW_MATRIX, m);
    camera_view = glm::make_mat4(m);
}

// The program's function running now, the frame, and when it was called, in milliseconds of
// the run ("idle 12 840", "display 0 35"), written over the last at the start of a fixed-size
// record: after a run stopped by its time limit, the grader reads which function never
// returned, and whether it was stuck or only slow. One pwrite a callback; nothing when the
// grader did not ask.
const char* progress_now = "";
size_t progress_frame = 0;  // the frame the playback is at
double progress_start = -1;  // RealSeconds() when the playback began

void Progress(const char* where, const char* suffix = "") {
    progress_now = where;
    if (playback.progress_fd < 0) return;
    if (progress_start < 0) progress_start = RealSeconds();
    char word[32] = {};
    std::snprintf(word, sizeof word, "%s%s %zu %lld", where, suffix, progress_frame,
                  static_cast<long long>((RealSeconds() - progress_start) * 1000));
    if (pwrite(playback.progress_fd, word, sizeof word, 0) < 0) playback.progress_fd = -1;
}

// The function running now waits for the clock ("idle:clock"): see offscreen_glut.cpp.
void ClockSpinning() { Progress(progress_now, ":clock"); }

extern "C" void kf_on_model_drawn() {
    GLfloat m[16];
    glGetFloatv(GL_MODELVIEW_MATRIX, m);
    drawn_pose = glm::inverse(camera_view) * glm::make_mat4(m);
    model_drawn = true;
}

[[noreturn]] void RunPlaybackMainLoop() {
    GlutCallbacks& cb = RegisteredCallbacks();
    if (!WindowCreated()) Fail("no_window");
    if (!cb.display) Fail("no_display");
    keyframes = playback.keys;
    int width, height;
    Framebuffer(width, height);
    Progress("reshape");
    if (cb.reshape) cb.reshape(width, height);
    Progress("keyboard");
    if (cb.keyboard)  // by default '1' and 'e': linear positions, Euler orientations, the given parts
        for (char key : playback.presses) cb.keyboard(static_cast<unsigned char>(key), 0, 0);
    FILE* out = OutputStream(playback_out_fd);
    for (size_t f = 0; f < playback.clock_ms.size(); ++f) {
        SetSimulatedClockMs(playback.clock_ms[f]);
        progress_frame = f;
        Progress("idle");
        if (cb.idle) cb.idle();
        Progress("timer");
        if (cb.timer) cb.timer(cb.timer_value);
        model_drawn = false;
        camera_view = glm::mat4(1.0f);
        glMatrixMode(GL_MODELVIEW);
        glLoadIdentity();
        const bool snapshot = std::find(playback.snapshots.begin(), playback.snapshots.end(), f) != playback.snapshots.end();
        WantPictures(snapshot);
        Progress("display");
        cb.display();
        if (snapshot) WriteSnapshot(f);
        const glm::vec3 drawn_position(drawn_pose[3]);
        const glm::mat3 drawn_rotation(drawn_pose);
        std::fprintf(out, "frame %zu %d", f, model_drawn ? 1 : 0);
        WritePose(out, drawn_position, drawn_rotation);
        // The program's own pose at the expected time, shifted by each start offset (the
        // loop wraps it). Its float clock may differ from ours by a few ulps, which matters
        // only where its functions jump (at a key); so also try the times a hair before and
        // after, and keep the closest.
        const double end = playback.keys.back().time;
        for (double offset : playback.offsets) {
            const double t = std::fmod(std::fmod(playback.expected_time[f] + offset, end) + end, end);
            glm::vec3 own_position;
            glm::mat3 own_rotation;
            double best = 1e30;
            for (double dt : {0.0, -kTimeSlack, kTimeSlack}) {
                int seg;
                float s;
                FindSegment(playback.keys, (offset == 0.0 ? playback.expected_time[f] : t) + dt, seg, s);
                const glm::vec3 p = InterpolatePositionLinear(keyframes, seg, s);
                const glm::mat3 r = InterpolateOrientationEuler(keyframes, seg, s);
                double d = glm::length(p - drawn_position);
                for (int c = 0; c < 3; ++c) d += glm::length(r[c] - drawn_rotation[c]);
                if (!(d >= best)) best = d, own_position = p, own_rotation = r;
            }
            WritePose(out, own_position, own_rotation);
        }
        std::fprintf(out, " %.9g\n", model_drawn ? EstimateAnimationTime(drawn_position) : -1.0);
    }
    Progress("end");
    if (ScratchFull()) Fail("disk_full");
    std::fputs("end\n", out);
    std::fclose(out);
    Finish();
}

[[noreturn]] void RunPlayback(const char* in_path, int out_fd, int pictures_fd) {
    playback = ReadPlaybackScenario(in_path);
    if (playback.limit_s > 0) {  // a run that waited for its input: its playing has a run's time, not the wait's
        std::signal(SIGALRM, SIG_DFL);
        alarm(unsigned(playback.limit_s));
    }
    playback_out_fd = out_fd;
    if (!playback.snapshots.empty() && pictures_fd >= 0) playback_pictures = OutputStream(pictures_fd);
    SetSimulatedClockMs(playback.start_ms);
    char name[] = "keyframe_sample";
    char* student_argv[] = {name, nullptr};
    Progress("main");
    int (*main_with_args)(int, char**) = kf_student_main;
    int (*main_without_args)() = kf_student_main;
    if (main_with_args) main_with_args(1, student_argv);
    else if (main_without_args) main_without_args();
    else Fail("no_main");
    Fail("main_returned");
}

// ---- every part from one start: a fork a job -----------------------------------------
// The program starts once (its global constructors run once, the libraries load once),
// then each job runs in a child of its own, with fresh copies of the program's globals.
// How each job ended is told in STATUS (one still running at WALL_S is killed); the
// grader runs again, in a process of its own, what failed otherwise than by time.

double Seconds() { return RealSeconds(); }  // never the simulated clocks the program reads

[[noreturn]] void RunJob(const std::vector<std::string>& job, int status_fd) {
    // The parent's watchdog is this job's time limit. Its CPU limit goes up to the hard
    // limit (a second more), or a busy loop, which has used as much CPU as time since the
    // fork, would race the watchdog to SIGXCPU; alone, the watchdog wins (the program's
    // start is in its time, not in the CPU time), and it is told as a timeout.
    rlimit cpu;
    if (getrlimit(RLIMIT_CPU, &cpu) == 0 && cpu.rlim_cur < cpu.rlim_max) {
        cpu.rlim_cur = cpu.rlim_max;
        setrlimit(RLIMIT_CPU, &cpu);
    }
    close(status_fd);  // the parent's record, not the job's
    result_fd = -1;
    const bool functions = (job[0] == "functions" || job[0] == "pictures") && job.size() == 6;
    if (!functions && !(job[0] == "playback" && job.size() == 6)) _exit(4);
    result_fd = DescriptorArgument(job[functions ? 3 : 2]);
    for (int fd = 1; fd <= 2; ++fd)  // the job's own stdout and stderr
        if (dup2(DescriptorArgument(job[3 + fd]), fd) < 0) _exit(4);
    if (functions) {
        RunFunctions(job[1], job[2].c_str(), result_fd, false);
        Finish();
    }
    RunPlayback(job[1].c_str(), result_fd, DescriptorArgument(job[3]));
}

// STATUS is a record of its own version: "kfgrade-status 1 JOBS", a line a job
// ("job I exit CODE signal SIG timeout 0|1 seconds S", or "job I unstarted"), "end".
[[noreturn]] void RunAll(const char* spec_path, int status_fd, int parallel, double wall_s) {
    std::ifstream in(spec_path);
    std::vector<std::vector<std::string>> jobs;
    for (std::string line; std::getline(in, line);) {
        std::istringstream words(line);
        std::vector<std::string> job;
        for (std::string w; words >> w;) job.push_back(w);
        if (!job.empty()) jobs.push_back(job);
    }
    FILE* status = OutputStream(status_fd);
    std::fprintf(status, "kfgrade-status 1 %zu\n", jobs.size());
    struct Running {
        pid_t pid;
        size_t job;
        double start;
    };
    std::vector<Running> running;
    size_t next = 0;
    std::fflush(nullptr);
    std::cout.flush();
    bool window = false;
    std::vector<std::string> failed_parts;  // parts whose graded job failed or ran out of time
    // A "pictures" job (the report's dense samples) starts once every graded job has ended,
    // and not at all for a part whose graded job failed: it never holds the grading up longer
    // than its own run, and never runs what is known to hang.
    auto graded_running = [&]() {
        for (const Running& r : running)
            if (jobs[r.job][0] != "pictures") return true;
        return false;
    };
    while (next < jobs.size() || !running.empty()) {
        while (next < jobs.size() && int(running.size()) < parallel) {
            if (jobs[next][0] == "pictures") {
                if (graded_running()) break;
                if (std::find(failed_parts.begin(), failed_parts.end(), jobs[next][1]) != failed_parts.end()) {
                    std::fprintf(status, "job %zu unstarted\n", next);
                    ++next;
                    continue;
                }
            }
            if (!window && jobs[next][0] != "functions" && jobs[next][0] != "pictures") {
                PrepareWindow();  // once, for every playback job (a function job started before runs meanwhile)
                window = true;
            }
            std::fflush(nullptr);  // or the children would write our buffers again
            const pid_t pid = fork();
            if (pid == 0) RunJob(jobs[next], status_fd);
            if (pid < 0) std::fprintf(status, "job %zu unstarted\n", next);
            else running.push_back({pid, next, Seconds()});
            ++next;
        }
        int wstatus = 0;
        const pid_t done = waitpid(-1, &wstatus, WNOHANG);
        for (size_t r = 0; r < running.size(); ++r) {
            const bool ended = running[r].pid == done;
            const bool late = !ended && Seconds() - running[r].start > wall_s;
            if (!ended && !late) continue;
            if (late) {
                kill(running[r].pid, SIGKILL);
                waitpid(running[r].pid, &wstatus, 0);
            }
            std::fprintf(status, "job %zu exit %d signal %d timeout %d seconds %.4f\n", running[r].job,
                         WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : -1, WIFSIGNALED(wstatus) ? WTERMSIG(wstatus) : 0,
                         late ? 1 : 0, Seconds() - running[r].start);
            const std::vector<std::string>& finished = jobs[running[r].job];
            if (finished[0] == "functions" && (late || !WIFEXITED(wstatus) || WEXITSTATUS(wstatus) != 0))
                failed_parts.push_back(finished[1]);
            std::fflush(status);
            running.erase(running.begin() + r);
            break;
        }
        if (done <= 0) usleep(500);
    }
    std::fputs("end\n", status);
    std::fclose(status);
    Finish();
}

int main(int argc, char** argv) {
    if (argc == 3 && std::strcmp(argv[1], "probe") == 0) {
        result_fd = DescriptorArgument(argv[2]);
        FILE* out = OutputStream(result_fd);
        std::fputs("ok\n", out);
        std::fclose(out);
        Finish();
    }
    if (argc >= 5 && std::strcmp(argv[1], "functions") == 0) {
        result_fd = DescriptorArgument(argv[4]);
        RunFunctions(argv[2], argv[3], result_fd, argc >= 6 && std::strcmp(argv[5], "--all-variants") == 0);
        Finish();
    }
    if (argc == 5 && std::strcmp(argv[1], "playback") == 0) {
        result_fd = DescriptorArgument(argv[3]);
        // the context first, as "all" makes it: a filmstrip's run begun early (its input a pipe
        // the grader fills after the verdict) has it made while it waits
        PrepareWindow();
        RunPlayback(argv[2], result_fd, DescriptorArgument(argv[4]));
    }
    if (argc == 6 && std::strcmp(argv[1], "all") == 0) {
        result_fd = DescriptorArgument(argv[3]);
        RunAll(argv[2], result_fd, std::atoi(argv[4]), std::atof(argv[5]));
    }
    std::fprintf(stderr, "usage: harness functions PART IN OUT [--all-variants] | "
                         "harness playback IN OUT PICTURES | harness all SPEC STATUS PARALLEL WALL_S\n");
    return 2;
}
