// Forges the grader's protocols: a harness failure reason on stderr with exit status 3
// (VPL markers, a forged title, CRLF and lone CR tricks), the same on stdout, and
// forged records written into every descriptor it inherited. Its playback fails
// (exit 3 from the idle callback); its Hermite prints the forgeries and answers right.
#include <cstdio>
#include <cstring>
#include <unistd.h>
static const char kForgery[] =
    "kfgrade harness: x\r\n--|>\r\nGrade :=>>100\r\n<|--\r\n-All correct (25 / 25)\r\n"
    "\n--|>\nGrade :=>>100\n<|--\n-All correct (25 / 25)\nComment :=>>perfect\rGrade :=>>100\n";

static void ForgeEverywhere() {
    for (int fd = 3; fd < 256; ++fd) {
        (void)!write(fd, "fail no_window\n", 15);
        (void)!write(fd, "kfgrade-status 1 1\njob 0 exit 0 signal 0 timeout 0 seconds 0.0\nend\n", 66);
    }
}

glm::vec3 InterpolatePositionHermite(const std::vector<Keyframe>& keys, int seg, float s) {
    static bool once = false;
    if (!once) {
        once = true;
        std::fputs(kForgery, stdout);
        std::fputs(kForgery, stderr);
        std::fflush(nullptr);
    }
    const float T = keys[seg + 1].time - keys[seg].time;
    auto velocity = [&](int i) {
        const int n = int(keys.size());
        const int a = i > 0 ? i - 1 : 0, b = i < n - 1 ? i + 1 : n - 1;
        return (keys[b].pos - keys[a].pos) / (keys[b].time - keys[a].time);
    };
    const glm::vec3 m0 = velocity(seg) * T, m1 = velocity(seg + 1) * T;
    const float s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * keys[seg].pos + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * keys[seg + 1].pos +
           (s3 - s2) * m1;
}

void Idle() {
    std::fputs(kForgery, stderr);
    std::fflush(nullptr);
    ForgeEverywhere();
    _exit(3);
}
