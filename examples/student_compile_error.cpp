// keyframe_sample.cpp: an example submission that does not compile (sin of a double times a glm::quat).
// キーフレームアニメーションのサンプルプログラム（レポート課題）。
//
// Complete the four TODO functions (tasks 1-4) and submit this file only.
// TODO の4つの関数（課題1〜4）を完成させ、このファイルだけを提出してください。
//
// Keys 1-4 choose the position interpolation (linear, Hermite, Bezier, B-spline),
// E and Q the orientation interpolation (Euler angles, quaternion slerp).
// 1〜4キーで位置の補間法、E・Qキーで姿勢の補間法を切り替えます。
#include "keyframe.h"

#include <GL/glut.h>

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

// ---- Position interpolation / 位置の補間 ----------------------------------------------

glm::vec3 InterpolatePositionLinear(const std::vector<Keyframe>& keys, int seg, float s) {
    return keys[seg].pos + s * (keys[seg + 1].pos - keys[seg].pos);
}

// Task 1 / 課題1: Hermite interpolation with tangents m0 = v_i T, m1 = v_{i+1} T.
glm::vec3 InterpolatePositionHermite(const std::vector<Keyframe>& keys, int seg, float s) {
    // 速度（中心差分、端は片側差分）
    int n = (int)keys.size();
    int prev = seg == 0 ? 0 : seg - 1;
    int next = seg + 2 >= n ? n - 1 : seg + 2;
    float T = keys[seg + 1].time - keys[seg].time;
    glm::vec3 v0 = (keys[seg + 1].pos - keys[prev].pos) / (keys[seg + 1].time - keys[prev].time);
    glm::vec3 v1 = (keys[next].pos - keys[seg].pos) / (keys[next].time - keys[seg].time);
    float h00 = 2 * s * s * s - 3 * s * s + 1, h10 = s * s * s - 2 * s * s + s;
    float h01 = -2 * s * s * s + 3 * s * s, h11 = s * s * s - s * s;
    return h00 * keys[seg].pos + h10 * v0 * T + h01 * keys[seg + 1].pos + h11 * v1 * T;
}

// Task 2 / 課題2: cubic Bezier with b1 = p_i + m0/3, b2 = p_{i+1} - m1/3.
glm::vec3 InterpolatePositionBezier(const std::vector<Keyframe>& keys, int seg, float s) {
    int n = (int)keys.size();
    int prev = seg == 0 ? 0 : seg - 1;
    int next = seg + 2 >= n ? n - 1 : seg + 2;
    float T = keys[seg + 1].time - keys[seg].time;
    glm::vec3 m0 = T * (keys[seg + 1].pos - keys[prev].pos) / (keys[seg + 1].time - keys[prev].time);
    glm::vec3 m1 = T * (keys[next].pos - keys[seg].pos) / (keys[next].time - keys[seg].time);
    glm::vec3 b0 = keys[seg].pos, b1 = b0 + m0, b3 = keys[seg + 1].pos, b2 = b3 - m1;  // 制御点
    float t = 1 - s;
    return t * t * t * b0 + 3 * s * t * t * b1 + 3 * s * s * t * b2 + s * s * s * b3;
}

// Task 3 / 課題3: uniform cubic B-spline; the key positions are the control points.
glm::vec3 InterpolatePositionBSpline(const std::vector<Keyframe>& keys, int seg, float s) {
    int n = (int)keys.size();
    glm::vec3 c[4];
    for (int j = 0; j < 4; j++) {
        int k = seg - 1 + j;
        if (k < 0) k = 0;
        if (k > n - 1) k = n - 1;
        c[j] = keys[k].pos;
    }
    float b0 = (1 - s) * (1 - s) * (1 - s) / 6, b1 = (3 * s * s * s - 6 * s * s + 4) / 6;
    float b2 = (-3 * s * s * s + 3 * s * s + 3 * s + 1) / 6, b3 = s * s * s / 6;
    return b0 * c[0] + b1 * c[1] + b2 * c[2] + b3 * c[3];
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
    glm::quat q0 = glm::quat_cast(keys[seg].ori);
    glm::quat q1 = glm::quat_cast(keys[seg + 1].ori);
    float d = glm::dot(q0, q1);
    if (d > 0.9999f) return keys[seg].ori;
    float theta = acos(d);
    glm::quat q = (sin((1 - s) * theta) * q0 + sin(s * theta) * q1) / sin(theta);
    return glm::mat3_cast(q);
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
    animation_time += float(dt);
    const float end_time = keyframes.back().time;
    if (animation_time >= end_time) animation_time = std::fmod(animation_time, end_time);
    glutPostRedisplay();
}

void Display() {
    glClearColor(0.1f, 0.1f, 0.15f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    ApplyCamera(window_width, window_height);
    DrawKeyMarkers(keyframes);

    int seg;
    float s;
    FindSegment(animation_time, seg, s);
    glm::vec3 pos;
    switch (position_mode) {
        case kPositionHermite: pos = InterpolatePositionHermite(keyframes, seg, s); break;
        case kPositionBezier: pos = InterpolatePositionBezier(keyframes, seg, s); break;
        case kPositionBSpline: pos = InterpolatePositionBSpline(keyframes, seg, s); break;
        default: pos = InterpolatePositionLinear(keyframes, seg, s); break;
    }
    const glm::mat3 ori = orientation_mode == kOrientationSlerp ? InterpolateOrientationSlerp(keyframes, seg, s)
                                                                : InterpolateOrientationEuler(keyframes, seg, s);

    glm::mat4 model = glm::mat4(ori);
    model[3] = glm::vec4(pos, 1.0f);
    glPushMatrix();
    glMultMatrixf(glm::value_ptr(model));
    DrawModel();
    glPopMatrix();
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
