// keyframe_sample.cpp: keyframe animation, the model answer.
// キーフレームアニメーション（模範解答）。
//
// Keys 1-4 choose the position interpolation (linear, Hermite, Bezier, B-spline),
// E and Q the orientation interpolation (Euler angles, quaternion slerp); Space pauses,
// N steps one frame, R restarts.
// 1〜4キーで位置の補間法、E・Qキーで姿勢の補間法を切り替えます。スペースで一時停止、
// N で1フレーム進め、R で最初から再生します。
#include "keyframe.h"

#include <GL/glut.h>

#include <cstdio>

// ---- Keyframes / キーフレーム ------------------------------------------------------

void InitKeyframes() {
    keyframes = {
        {0.0f, glm::vec3(-4.0f, 0.0f, 0.0f), ConvEulerToMat(0.0f, 0.0f, 0.0f)},
        {1.0f, glm::vec3(-2.0f, 2.0f, -1.0f), ConvEulerToMat(glm::radians(90.0f), glm::radians(20.0f), 0.0f)},
        {2.5f, glm::vec3(1.0f, 1.0f, 1.0f), ConvEulerToMat(glm::radians(170.0f), 0.0f, glm::radians(30.0f))},
        {3.0f, glm::vec3(3.0f, -1.0f, 0.0f), ConvEulerToMat(glm::radians(-120.0f), glm::radians(-30.0f), 0.0f)},
        {4.5f, glm::vec3(4.0f, 1.0f, -2.0f), ConvEulerToMat(glm::radians(-20.0f), 0.0f, glm::radians(-45.0f))},
    };
}

// ---- Playback state / 再生の状態 -----------------------------------------------------

enum PositionMode { kPositionLinear, kPositionHermite, kPositionBezier, kPositionBSpline };
enum OrientationMode { kOrientationEuler, kOrientationSlerp };

static PositionMode position_mode = kPositionLinear;
static OrientationMode orientation_mode = kOrientationEuler;
static float animation_time = 0.0f;  // seconds into the animation / アニメーション時刻
static double previous_time = 0.0;   // the clock at the last idle call / 前回の時刻
static int window_width = 640, window_height = 480;
static bool paused = false;  // Space pauses and resumes / スペースキーで一時停止・再開

// ---- Position interpolation / 位置の補間 ----------------------------------------------

glm::vec3 InterpolatePositionLinear(const std::vector<Keyframe>& keys, int seg, float s) {
    return keys[seg].pos + s * (keys[seg + 1].pos - keys[seg].pos);
}

// Velocity at key i: central difference inside, one-sided at the ends.
// キー i での速度（内側は中心差分、両端は片側差分）。
static glm::vec3 KeyVelocity(const std::vector<Keyframe>& keys, int i) {
    const int n = int(keys.size());
    const int a = i > 0 ? i - 1 : 0;
    const int b = i < n - 1 ? i + 1 : n - 1;
    return (keys[b].pos - keys[a].pos) / (keys[b].time - keys[a].time);
}

// Task 1 / 課題1: Hermite interpolation with tangents m0 = v_i T, m1 = v_{i+1} T.
glm::vec3 InterpolatePositionHermite(const std::vector<Keyframe>& keys, int seg, float s) {
    const float T = keys[seg + 1].time - keys[seg].time;
    const glm::vec3 m0 = KeyVelocity(keys, seg) * T;
    const glm::vec3 m1 = KeyVelocity(keys, seg + 1) * T;
    const float s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * keys[seg].pos + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * keys[seg + 1].pos +
           (s3 - s2) * m1;
}

// Task 2 / 課題2: cubic Bezier with b1 = p_i + m0/3, b2 = p_{i+1} - m1/3.
glm::vec3 InterpolatePositionBezier(const std::vector<Keyframe>& keys, int seg, float s) {
    const float T = keys[seg + 1].time - keys[seg].time;
    const glm::vec3 b0 = keys[seg].pos;
    const glm::vec3 b3 = keys[seg + 1].pos;
    const glm::vec3 b1 = b0 + KeyVelocity(keys, seg) * T / 3.0f;
    const glm::vec3 b2 = b3 - KeyVelocity(keys, seg + 1) * T / 3.0f;
    const float u = 1 - s;
    return u * u * u * b0 + 3 * s * u * u * b1 + 3 * s * s * u * b2 + s * s * s * b3;
}

// Task 3 / 課題3: uniform cubic B-spline; the key positions are the control points.
glm::vec3 InterpolatePositionBSpline(const std::vector<Keyframe>& keys, int seg, float s) {
    const int n = int(keys.size());
    auto c = [&](int j) { return keys[glm::clamp(j, 0, n - 1)].pos; };
    const float u = 1 - s, s2 = s * s, s3 = s2 * s;
    return (u * u * u * c(seg - 1) + (3 * s3 - 6 * s2 + 4) * c(seg) + (-3 * s3 + 3 * s2 + 3 * s + 1) * c(seg + 1) +
            s3 * c(seg + 2)) /
           6.0f;
}

// ---- Orientation / 姿勢 ------------------------------------------------------------

// M = Ry(yaw) Rx(pitch) Rz(roll). ori[col][row]: R02 is m[2][0].
void ConvMatToEuler(const glm::mat3& m, float& yaw, float& pitch, float& roll) {
    yaw = std::atan2(m[2][0], m[2][2]);
    pitch = std::asin(glm::clamp(-m[2][1], -1.0f, 1.0f));
    roll = std::atan2(m[0][1], m[1][1]);
}

glm::mat3 ConvEulerToMat(float yaw, float pitch, float roll) {
    return glm::mat3(glm::eulerAngleYXZ(yaw, pitch, roll));
}

// Euler angles, interpolated one by one; yaw goes the short way across +-180 degrees.
// オイラー角を個別に線形補間。ヨー角は ±180° をまたぐとき近い方を回ります。
glm::mat3 InterpolateOrientationEuler(const std::vector<Keyframe>& keys, int seg, float s) {
    float yaw0, pitch0, roll0, yaw1, pitch1, roll1;
    ConvMatToEuler(keys[seg].ori, yaw0, pitch0, roll0);
    ConvMatToEuler(keys[seg + 1].ori, yaw1, pitch1, roll1);
    float dyaw = yaw1 - yaw0;
    if (dyaw > glm::pi<float>()) dyaw -= 2 * glm::pi<float>();
    if (dyaw <= -glm::pi<float>()) dyaw += 2 * glm::pi<float>();
    return ConvEulerToMat(yaw0 + s * dyaw, pitch0 + s * (pitch1 - pitch0), roll0 + s * (roll1 - roll0));
}

// Task 4 / 課題4: quaternion slerp; negate one quaternion when the dot product is negative.
// 内積が負なら片方の符号を反転（共役チェック）してから球面線形補間。
glm::mat3 InterpolateOrientationSlerp(const std::vector<Keyframe>& keys, int seg, float s) {
    const glm::quat q0 = glm::quat_cast(keys[seg].ori);
    glm::quat q1 = glm::quat_cast(keys[seg + 1].ori);
    float cos_theta = glm::dot(q0, q1);
    if (cos_theta < 0.0f) {
        q1 = -q1;
        cos_theta = -cos_theta;
    }
    glm::quat q;
    if (cos_theta > 0.9995f) {
        q = glm::normalize(q0 * (1.0f - s) + q1 * s);
    } else {
        const float theta = std::acos(cos_theta);
        q = (std::sin((1.0f - s) * theta) * q0 + std::sin(s * theta) * q1) / std::sin(theta);
    }
    return glm::mat3_cast(glm::normalize(q));
}

// ---- Playback / 再生 --------------------------------------------------------------

// The segment that contains animation time t, and the local parameter s in it.
// 時刻 t を含む区間 seg とその中の局所パラメータ s。
static void FindSegment(float t, int& seg, float& s) {
    const int last = int(keyframes.size()) - 2;
    seg = 0;
    while (seg < last && t >= keyframes[seg + 1].time) ++seg;
    s = (t - keyframes[seg].time) / (keyframes[seg + 1].time - keyframes[seg].time);
    s = glm::clamp(s, 0.0f, 1.0f);
}

// Advances the animation by the clock's elapsed time, at most 0.1 s a call.
// 前回からの経過時間だけ進めます（最大 0.1 秒）。フレームレートに依らず一定速度。
void Idle() {
    const double now = GetElapsedSeconds();
    double dt = now - previous_time;
    previous_time = now;
    if (dt > 0.1) dt = 0.1;
    if (!paused) animation_time += float(dt);
    const float end_time = keyframes.back().time;
    if (animation_time >= end_time) animation_time = std::fmod(animation_time, end_time);
    glutPostRedisplay();
}

// The position of the current method at (seg, s). 現在の補間法による位置。
static glm::vec3 CurrentPosition(int seg, float s) {
    switch (position_mode) {
        case kPositionHermite: return InterpolatePositionHermite(keyframes, seg, s);
        case kPositionBezier: return InterpolatePositionBezier(keyframes, seg, s);
        case kPositionBSpline: return InterpolatePositionBSpline(keyframes, seg, s);
        default: return InterpolatePositionLinear(keyframes, seg, s);
    }
}

void Display() {
    glClearColor(0.1f, 0.1f, 0.15f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    ApplyCamera(window_width, window_height);
    DrawKeyMarkers(keyframes);

    // The path of the current position method, 32 points a segment. 現在の補間法の軌跡。
    std::vector<glm::vec3> path;
    for (int seg = 0; seg + 1 < int(keyframes.size()); ++seg)
        for (int i = 0; i <= 32; ++i) path.push_back(CurrentPosition(seg, i / 32.0f));
    DrawPath(path);

    int seg;
    float s;
    FindSegment(animation_time, seg, s);
    const glm::vec3 pos = CurrentPosition(seg, s);
    const glm::mat3 ori = orientation_mode == kOrientationSlerp ? InterpolateOrientationSlerp(keyframes, seg, s)
                                                                : InterpolateOrientationEuler(keyframes, seg, s);

    glm::mat4 model = glm::mat4(ori);
    model[3] = glm::vec4(pos, 1.0f);
    glPushMatrix();
    glMultMatrixf(glm::value_ptr(model));
    DrawModel();
    glPopMatrix();

    static const char* const kPositionNames[] = {"linear", "Hermite", "Bezier", "B-spline"};
    static const char* const kOrientationNames[] = {"Euler angles", "quaternion slerp"};
    char lines[3][80];
    std::snprintf(lines[0], sizeof lines[0], "position: %s  [1-4]", kPositionNames[position_mode]);
    std::snprintf(lines[1], sizeof lines[1], "orientation: %s  [E, Q]", kOrientationNames[orientation_mode]);
    std::snprintf(lines[2], sizeof lines[2], "t = %.2f / %.2f s%s", animation_time, keyframes.back().time,
                  paused ? "  (paused)" : "");
    const char* const hud[] = {lines[0], lines[1], lines[2], "Space: pause   N: step   R: restart   Esc: quit"};
    DrawHud(hud, 4, window_width, window_height);
    glutSwapBuffers();
}

void Reshape(int width, int height) {
    window_width = width;
    window_height = height;
}

void Keyboard(unsigned char key, int, int) {
    switch (key) {
        case '1': position_mode = kPositionLinear; break;
        case '2': position_mode = kPositionHermite; break;
        case '3': position_mode = kPositionBezier; break;
        case '4': position_mode = kPositionBSpline; break;
        case 'e': case 'E': orientation_mode = kOrientationEuler; break;
        case 'q': case 'Q': orientation_mode = kOrientationSlerp; break;
        case ' ': paused = !paused; break;
        case 'n': case 'N':  // one frame (1/30 s) on, while paused / 一時停止中に 1/30 秒進める
            paused = true;
            animation_time = std::fmod(animation_time + 1.0f / 30.0f, keyframes.back().time);
            break;
        case 'r': case 'R': animation_time = 0.0f; break;
        case 27: exit(0);
    }
}

int main(int argc, char** argv) {
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_RGBA | GLUT_DOUBLE | GLUT_DEPTH);
    glutInitWindowSize(window_width, window_height);
    glutCreateWindow("Keyframe animation");
    InitKeyframes();
    glutDisplayFunc(Display);
    glutReshapeFunc(Reshape);
    glutIdleFunc(Idle);
    glutKeyboardFunc(Keyboard);
    previous_time = GetElapsedSeconds();
    glutMainLoop();
    return 0;
}
