// keyframe_sample.cpp  課題レポート提出用
// 学籍番号 24X0000  氏名 山田太郎
// 変更点：課題1～4を実装。デバッグ用に printf を残しています。スペースキーで一時停止。
#include "keyframe.h"

#include <GL/glut.h>
#include <stdio.h>
#include <math.h>
#include <algorithm>

// キーフレームの設定
void InitKeyframes() {
    keyframes.clear();
    Keyframe k;
    k.time = 0.0f; k.pos = glm::vec3(-4, 0, 0); k.ori = ConvEulerToMat(0, 0, 0); keyframes.push_back(k);
    k.time = 1.0f; k.pos = glm::vec3(-2, 2, -1); k.ori = ConvEulerToMat(glm::radians(90.0f), glm::radians(20.0f), 0); keyframes.push_back(k);
    k.time = 2.5f; k.pos = glm::vec3(1, 1, 1); k.ori = ConvEulerToMat(glm::radians(170.0f), 0, glm::radians(30.0f)); keyframes.push_back(k);
    k.time = 3.0f; k.pos = glm::vec3(3, -1, 0); k.ori = ConvEulerToMat(glm::radians(-120.0f), glm::radians(-30.0f), 0); keyframes.push_back(k);
    k.time = 4.5f; k.pos = glm::vec3(4, 1, -2); k.ori = ConvEulerToMat(glm::radians(-20.0f), 0, glm::radians(-45.0f)); keyframes.push_back(k);
}

int pmode = 0;      // 0:線形 1:エルミート 2:ベジェ 3:Bスプライン
int omode = 0;      // 0:オイラー角 1:クォータニオン
float anim_t = 0;   // アニメーション時刻
int prev_ms = 0;    // 前回の時刻（ミリ秒）
bool paused = false;
int win_w = 640, win_h = 480;
int frame_count = 0;

glm::vec3 InterpolatePositionLinear(const std::vector<Keyframe>& keys, int seg, float s) {
    return keys[seg].pos + s * (keys[seg + 1].pos - keys[seg].pos);
}

// キー i での速度ベクトル（端は片側差分）
glm::vec3 velocity(const std::vector<Keyframe>& keys, int i)
{
    int n = (int)keys.size();
    int a, b;
    if (i == 0) { a = 0; b = 1; }
    else if (i == n - 1) { a = n - 2; b = n - 1; }
    else { a = i - 1; b = i + 1; }
    return (keys[b].pos - keys[a].pos) / (keys[b].time - keys[a].time);
}

// 課題1 エルミート補間
glm::vec3 InterpolatePositionHermite(const std::vector<Keyframe>& keys, int seg, float s)
{
    float T = keys[seg + 1].time - keys[seg].time;   // 区間の長さ
    glm::vec3 p0 = keys[seg].pos, p1 = keys[seg + 1].pos;
    glm::vec3 m0 = velocity(keys, seg) * T;           // 接線（T倍を忘れない！）
    glm::vec3 m1 = velocity(keys, seg + 1) * T;
    float h00 = 2*s*s*s - 3*s*s + 1;
    float h10 = s*s*s - 2*s*s + s;
    float h01 = -2*s*s*s + 3*s*s;
    float h11 = s*s*s - s*s;
    return h00*p0 + h10*m0 + h01*p1 + h11*m1;
}

// 課題2 ベジェ曲線（ド・カステリョのアルゴリズムで計算）
glm::vec3 lerp3(glm::vec3 a, glm::vec3 b, float t) { return a + (b - a) * t; }

glm::vec3 InterpolatePositionBezier(const std::vector<Keyframe>& keys, int seg, float s)
{
    float T = keys[seg + 1].time - keys[seg].time;
    glm::vec3 b0 = keys[seg].pos;
    glm::vec3 b3 = keys[seg + 1].pos;
    glm::vec3 b1 = b0 + velocity(keys, seg) * T / 3.0f;
    glm::vec3 b2 = b3 - velocity(keys, seg + 1) * T / 3.0f;
    glm::vec3 c0 = lerp3(b0, b1, s), c1 = lerp3(b1, b2, s), c2 = lerp3(b2, b3, s);
    glm::vec3 d0 = lerp3(c0, c1, s), d1 = lerp3(c1, c2, s);
    return lerp3(d0, d1, s);
}

// 課題3 一様3次Bスプライン
glm::vec3 InterpolatePositionBSpline(const std::vector<Keyframe>& keys, int seg, float s)
{
    int n = (int)keys.size();
    glm::vec3 c[4];
    for (int j = 0; j < 4; j++) {
        int idx = seg - 1 + j;
        idx = std::max(0, std::min(idx, n - 1));   // 添字をクランプ
        c[j] = keys[idx].pos;
    }
    float b0 = (1 - s) * (1 - s) * (1 - s) / 6.0f;
    float b1 = (3 * s * s * s - 6 * s * s + 4) / 6.0f;
    float b2 = (-3 * s * s * s + 3 * s * s + 3 * s + 1) / 6.0f;
    float b3 = s * s * s / 6.0f;
    return b0 * c[0] + b1 * c[1] + b2 * c[2] + b3 * c[3];
}

void ConvMatToEuler(const glm::mat3& m, float& yaw, float& pitch, float& roll) {
    yaw = atan2(m[2][0], m[2][2]);
    pitch = asin(glm::clamp(-m[2][1], -1.0f, 1.0f));
    roll = atan2(m[0][1], m[1][1]);
}

glm::mat3 ConvEulerToMat(float yaw, float pitch, float roll) {
    return glm::mat3(glm::eulerAngleYXZ(yaw, pitch, roll));
}

glm::mat3 InterpolateOrientationEuler(const std::vector<Keyframe>& keys, int seg, float s) {
    float y0, p0, r0, y1, p1, r1;
    ConvMatToEuler(keys[seg].ori, y0, p0, r0);
    ConvMatToEuler(keys[seg + 1].ori, y1, p1, r1);
    float dy = y1 - y0;
    if (dy > M_PI) dy -= 2 * M_PI;
    if (dy <= -M_PI) dy += 2 * M_PI;
    return ConvEulerToMat(y0 + s * dy, p0 + s * (p1 - p0), r0 + s * (r1 - r0));
}

// 課題4 クォータニオンの球面線形補間
glm::mat3 InterpolateOrientationSlerp(const std::vector<Keyframe>& keys, int seg, float s)
{
    glm::quat q0 = glm::quat_cast(keys[seg].ori);
    glm::quat q1 = glm::quat_cast(keys[seg + 1].ori);
    float d = q0.w*q1.w + q0.x*q1.x + q0.y*q1.y + q0.z*q1.z;
    if (d < 0) {           // 共役解のチェック：内積が負なら -q1 を使う
        q1.w = -q1.w; q1.x = -q1.x; q1.y = -q1.y; q1.z = -q1.z;
        d = -d;
    }
    glm::quat q;
    if (d > 0.9999f) {     // ほぼ同じ姿勢：線形補間して正規化
        q = glm::normalize(q0 * (1 - s) + q1 * s);
    } else {
        float th = acosf(d);
        float w0 = sinf((1 - s) * th) / sinf(th);
        float w1 = sinf(s * th) / sinf(th);
        q = q0 * w0 + q1 * w1;
    }
    //printf("slerp seg=%d s=%f q=(%f %f %f %f)\n", seg, s, q.w, q.x, q.y, q.z);
    return glm::mat3_cast(q);
}

void FindSegment(float t, int& seg, float& s) {
    int last = (int)keyframes.size() - 2;
    seg = 0;
    while (seg < last && t >= keyframes[seg + 1].time) seg++;
    s = (t - keyframes[seg].time) / (keyframes[seg + 1].time - keyframes[seg].time);
    if (s < 0) s = 0;
    if (s > 1) s = 1;
}

void Idle() {
    int now = glutGet(GLUT_ELAPSED_TIME);
    float dt = (now - prev_ms) / 1000.0f;
    prev_ms = now;
    if (dt > 0.1f) dt = 0.1f;
    if (!paused) anim_t += dt;
    float end = keyframes[keyframes.size() - 1].time;
    while (anim_t >= end) anim_t -= end;
    frame_count++;
    if (frame_count % 30 == 0) printf("frame %d: t = %.3f (dt = %.4f)\n", frame_count, anim_t, dt);
    glutPostRedisplay();
}

void Display() {
    glClearColor(0.1f, 0.1f, 0.15f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    ApplyCamera(win_w, win_h);
    DrawKeyMarkers(keyframes);
    int seg; float s;
    FindSegment(anim_t, seg, s);
    glm::vec3 p;
    if (pmode == 1) p = InterpolatePositionHermite(keyframes, seg, s);
    else if (pmode == 2) p = InterpolatePositionBezier(keyframes, seg, s);
    else if (pmode == 3) p = InterpolatePositionBSpline(keyframes, seg, s);
    else p = InterpolatePositionLinear(keyframes, seg, s);
    glm::mat3 r = (omode == 1) ? InterpolateOrientationSlerp(keyframes, seg, s) : InterpolateOrientationEuler(keyframes, seg, s);
    glm::mat4 M(r);
    M[3] = glm::vec4(p, 1);
    glPushMatrix();
    glMultMatrixf(&M[0][0]);
    DrawModel();
    glPopMatrix();
    glutSwapBuffers();
}

void Reshape(int w, int h) { win_w = w; win_h = h; glViewport(0, 0, w, h); }

void Keyboard(unsigned char key, int x, int y) {
    if (key == '1') pmode = 0;
    if (key == '2') pmode = 1;
    if (key == '3') pmode = 2;
    if (key == '4') pmode = 3;
    if (key == 'e' || key == 'E') omode = 0;
    if (key == 'q' || key == 'Q') omode = 1;
    if (key == ' ') { paused = !paused; printf(paused ? "一時停止\n" : "再開\n"); }
    if (key == 'r') anim_t = 0;
    if (key == 27) exit(0);
}

int main(int argc, char* argv[]) {
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_RGBA | GLUT_DOUBLE | GLUT_DEPTH);
    glutInitWindowSize(win_w, win_h);
    glutCreateWindow("keyframe 24X0000");
    InitKeyframes();
    printf("キー数 = %d\n", (int)keyframes.size());
    glutDisplayFunc(Display);
    glutReshapeFunc(Reshape);
    glutIdleFunc(Idle);
    glutKeyboardFunc(Keyboard);
    prev_ms = glutGet(GLUT_ELAPSED_TIME);
    glutMainLoop();
    return 0;
}
