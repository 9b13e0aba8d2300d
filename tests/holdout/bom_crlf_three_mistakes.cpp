// キーフレームアニメーション 課題
// 自分で作ったキーフレーム（6個）で動かしています。
#include "keyframe.h"
#include <GL/glut.h>
#include <iostream>

using namespace std;
using namespace glm;

void InitKeyframes() {
    float t[6] = {0, 0.8f, 1.6f, 3.0f, 3.5f, 5.0f};
    float px[6] = {-4, -2, 0, 2, 3, 4}, py[6] = {0, 2, 1, -1, 0, 1};
    float yaw[6] = {0, 60, 150, -150, -60, 20};
    for (int i = 0; i < 6; i++) {
        Keyframe k;
        k.time = t[i];
        k.pos = vec3(px[i], py[i], 0.0f);
        k.ori = ConvEulerToMat(radians(yaw[i]), 0.0f, 0.0f);
        keyframes.push_back(k);
    }
}

static int posMode = 1, oriMode = 0;
static float now_t = 0;
static double before = 0;

vec3 InterpolatePositionLinear(const vector<Keyframe>& keys, int seg, float s) {
    return keys[seg].pos + s * (keys[seg + 1].pos - keys[seg].pos);
}

// 速度（中心差分）
vec3 Speed(int i) {
    int n = keyframes.size();
    if (i == 0) return (keyframes[1].pos - keyframes[0].pos) / (keyframes[1].time - keyframes[0].time);
    if (i == n - 1) return (keyframes[n - 1].pos - keyframes[n - 2].pos) / (keyframes[n - 1].time - keyframes[n - 2].time);
    return (keyframes[i + 1].pos - keyframes[i - 1].pos) / (keyframes[i + 1].time - keyframes[i - 1].time);
}

// 課題1
vec3 InterpolatePositionHermite(const vector<Keyframe>& keys, int seg, float s) {
    float T = keys[seg + 1].time - keys[seg].time;
    vec3 m0 = Speed(seg) * T, m1 = Speed(seg + 1) * T;
    float s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * keys[seg].pos + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * keys[seg + 1].pos + (s3 - s2) * m1;
}

// 課題2（制御点は接線の方向に置く）
vec3 InterpolatePositionBezier(const vector<Keyframe>& keys, int seg, float s) {
    int n = keys.size();
    float T = keys[seg + 1].time - keys[seg].time;
    int a = seg == 0 ? 0 : seg - 1, b = seg + 2 > n - 1 ? n - 1 : seg + 2;
    vec3 v0 = (keys[seg + 1].pos - keys[a].pos) / (keys[seg + 1].time - keys[a].time);
    vec3 v1 = (keys[b].pos - keys[seg].pos) / (keys[b].time - keys[seg].time);
    vec3 P0 = keys[seg].pos, P3 = keys[seg + 1].pos;
    vec3 P1 = P0 + v0 * T, P2 = P3 - v1 * T;
    float u = 1 - s;
    return u * u * u * P0 + 3 * u * u * s * P1 + 3 * u * s * s * P2 + s * s * s * P3;
}

// 課題3
vec3 InterpolatePositionBSpline(const vector<Keyframe>& keys, int seg, float s) {
    int n = keys.size();
    auto P = [&](int i) { return keys[i < 0 ? 0 : (i >= n ? n - 1 : i)].pos; };
    float u = 1 - s;
    return (u * u * u * P(seg - 1) + (3 * s * s * s - 6 * s * s + 4) * P(seg) +
            (-3 * s * s * s + 3 * s * s + 3 * s + 1) * P(seg + 1) + s * s * s * P(seg + 2)) / 6.0f;
}

void ConvMatToEuler(const mat3& m, float& yaw, float& pitch, float& roll) {
    yaw = atan2(m[2][0], m[2][2]);
    pitch = asin(glm::clamp(-m[2][1], -1.0f, 1.0f));
    roll = atan2(m[0][1], m[1][1]);
}

mat3 ConvEulerToMat(float yaw, float pitch, float roll) { return mat3(eulerAngleYXZ(yaw, pitch, roll)); }

mat3 InterpolateOrientationEuler(const vector<Keyframe>& keys, int seg, float s) {
    float y0, p0, r0, y1, p1, r1;
    ConvMatToEuler(keys[seg].ori, y0, p0, r0);
    ConvMatToEuler(keys[seg + 1].ori, y1, p1, r1);
    float d = y1 - y0;
    if (d > pi<float>()) d -= 2 * pi<float>();
    if (d <= -pi<float>()) d += 2 * pi<float>();
    return ConvEulerToMat(y0 + s * d, p0 + s * (p1 - p0), r0 + s * (r1 - r0));
}

// 課題4（GLM の mix で球面線形補間）
mat3 InterpolateOrientationSlerp(const vector<Keyframe>& keys, int seg, float s) {
    quat a = quat_cast(keys[seg].ori), b = quat_cast(keys[seg + 1].ori);
    return mat3_cast(mix(a, b, s));
}

void Idle() {
    double t = GetElapsedSeconds();
    double dt = t - before;
    before = t;
    if (dt > 0.1) dt = 0.1;
    now_t += dt;
    if (now_t >= keyframes.back().time) now_t = fmod(now_t, keyframes.back().time);
    glutPostRedisplay();
}

void Display() {
    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    ApplyCamera(640, 480);
    DrawKeyMarkers(keyframes);
    int seg = 0;
    while (seg < (int)keyframes.size() - 2 && now_t >= keyframes[seg + 1].time) seg++;
    float s = (now_t - keyframes[seg].time) / (keyframes[seg + 1].time - keyframes[seg].time);
    s = glm::clamp(s, 0.0f, 1.0f);
    vec3 p = posMode == 2 ? InterpolatePositionHermite(keyframes, seg, s)
           : posMode == 3 ? InterpolatePositionBezier(keyframes, seg, s)
           : posMode == 4 ? InterpolatePositionBSpline(keyframes, seg, s)
                          : InterpolatePositionLinear(keyframes, seg, s);
    mat3 r = oriMode ? InterpolateOrientationSlerp(keyframes, seg, s) : InterpolateOrientationEuler(keyframes, seg, s);
    mat4 M = mat4(r);
    M[3] = vec4(p, 1);
    glPushMatrix();
    glMultMatrixf(value_ptr(M));
    DrawModel();
    glPopMatrix();
    glutSwapBuffers();
}

void Keyboard(unsigned char key, int, int) {
    if (key >= '1' && key <= '4') posMode = key - '0';
    if (key == 'e') oriMode = 0;
    if (key == 'q') oriMode = 1;
    cout << "key " << key << " pos " << posMode << " ori " << oriMode << endl;
}

int main(int argc, char** argv) {
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_RGBA | GLUT_DOUBLE | GLUT_DEPTH);
    glutInitWindowSize(640, 480);
    glutCreateWindow("Keyframe");
    InitKeyframes();
    glutDisplayFunc(Display);
    glutIdleFunc(Idle);
    glutKeyboardFunc(Keyboard);
    before = GetElapsedSeconds();
    glutMainLoop();
    return 0;
}
