// keyframe_sample.cpp : コンソール アプリケーションのエントリ ポイントを定義します。
// Visual Studio 2019 で作成。timeGetTime で時間を計っています。
//

#include "stdafx.h"
#define _USE_MATH_DEFINES
#include <windows.h>
#include <mmsystem.h>
#include <tchar.h>
#include <math.h>
#include "keyframe.h"
#include <GL/glut.h>
#pragma comment(lib, "winmm.lib")

//--------------------------------------------------------------------
// キーフレーム
//--------------------------------------------------------------------
void InitKeyframes()
{
	keyframes.resize(5);
	keyframes[0] = { 0.0f, glm::vec3(-4.0f, 0.0f, 0.0f), ConvEulerToMat(0.0f, 0.0f, 0.0f) };
	keyframes[1] = { 1.0f, glm::vec3(-2.0f, 2.0f, -1.0f), ConvEulerToMat((float)(M_PI / 2), (float)(M_PI / 9), 0.0f) };
	keyframes[2] = { 2.5f, glm::vec3(1.0f, 1.0f, 1.0f), ConvEulerToMat((float)(M_PI * 17 / 18), 0.0f, (float)(M_PI / 6)) };
	keyframes[3] = { 3.0f, glm::vec3(3.0f, -1.0f, 0.0f), ConvEulerToMat((float)(-M_PI * 2 / 3), (float)(-M_PI / 6), 0.0f) };
	keyframes[4] = { 4.5f, glm::vec3(4.0f, 1.0f, -2.0f), ConvEulerToMat((float)(-M_PI / 9), 0.0f, (float)(-M_PI / 4)) };
}

int g_PosMode = 0;
int g_OriMode = 0;
float g_Time = 0.0f;
DWORD g_PrevTime = 0;

glm::vec3 InterpolatePositionLinear(const std::vector<Keyframe>& keys, int seg, float s)
{
	return keys[seg].pos + s * (keys[seg + 1].pos - keys[seg].pos);
}

glm::vec3 GetVelocity(const std::vector<Keyframe>& keys, int i)
{
	int n = (int)keys.size();
	int i0 = (i - 1 < 0) ? 0 : i - 1;
	int i1 = (i + 1 > n - 1) ? n - 1 : i + 1;
	return (keys[i1].pos - keys[i0].pos) / (keys[i1].time - keys[i0].time);
}

// 課題1：エルミート補間
glm::vec3 InterpolatePositionHermite(const std::vector<Keyframe>& keys, int seg, float s)
{
	float T = keys[seg + 1].time - keys[seg].time;
	glm::vec3 m0 = GetVelocity(keys, seg) * T;
	glm::vec3 m1 = GetVelocity(keys, seg + 1) * T;
	float H0 = 2 * powf(s, 3) - 3 * powf(s, 2) + 1;
	float H1 = powf(s, 3) - 2 * powf(s, 2) + s;
	float H2 = -2 * powf(s, 3) + 3 * powf(s, 2);
	float H3 = powf(s, 3) - powf(s, 2);
	return H0 * keys[seg].pos + H1 * m0 + H2 * keys[seg + 1].pos + H3 * m1;
}

// 課題2：ベジェ曲線
glm::vec3 InterpolatePositionBezier(const std::vector<Keyframe>& keys, int seg, float s)
{
	float T = keys[seg + 1].time - keys[seg].time;
	glm::vec3 P[4];
	P[0] = keys[seg].pos;
	P[3] = keys[seg + 1].pos;
	P[1] = P[0] + GetVelocity(keys, seg) * T / 3.0f;
	P[2] = P[3] - GetVelocity(keys, seg + 1) * T / 3.0f;
	glm::vec3 result(0.0f);
	float C[4] = { 1, 3, 3, 1 };
	for (int i = 0; i < 4; i++)
		result += C[i] * powf(s, (float)i) * powf(1 - s, (float)(3 - i)) * P[i];
	return result;
}

// 課題3：Bスプライン（最初の区間は添字が -1 にならないようにした）
glm::vec3 InterpolatePositionBSpline(const std::vector<Keyframe>& keys, int seg, float s)
{
	glm::vec3 P0 = (seg == 0) ? keys[0].pos : keys[seg - 1].pos;
	glm::vec3 P1 = keys[seg].pos;
	glm::vec3 P2 = keys[seg + 1].pos;
	glm::vec3 P3 = keys[seg + 2].pos;
	float B0 = powf(1 - s, 3) / 6;
	float B1 = (3 * powf(s, 3) - 6 * powf(s, 2) + 4) / 6;
	float B2 = (-3 * powf(s, 3) + 3 * powf(s, 2) + 3 * s + 1) / 6;
	float B3 = powf(s, 3) / 6;
	return B0 * P0 + B1 * P1 + B2 * P2 + B3 * P3;
}

void ConvMatToEuler(const glm::mat3& m, float& yaw, float& pitch, float& roll)
{
	yaw = atan2f(m[2][0], m[2][2]);
	pitch = asinf(glm::clamp(-m[2][1], -1.0f, 1.0f));
	roll = atan2f(m[0][1], m[1][1]);
}

glm::mat3 ConvEulerToMat(float yaw, float pitch, float roll)
{
	return glm::mat3(glm::eulerAngleYXZ(yaw, pitch, roll));
}

glm::mat3 InterpolateOrientationEuler(const std::vector<Keyframe>& keys, int seg, float s)
{
	float yaw0, pitch0, roll0, yaw1, pitch1, roll1;
	ConvMatToEuler(keys[seg].ori, yaw0, pitch0, roll0);
	ConvMatToEuler(keys[seg + 1].ori, yaw1, pitch1, roll1);
	float dyaw = yaw1 - yaw0;
	if (dyaw > (float)M_PI) dyaw -= 2 * (float)M_PI;
	if (dyaw <= -(float)M_PI) dyaw += 2 * (float)M_PI;
	return ConvEulerToMat(yaw0 + s * dyaw, pitch0 + s * (pitch1 - pitch0), roll0 + s * (roll1 - roll0));
}

// 課題4：球面線形補間
glm::mat3 InterpolateOrientationSlerp(const std::vector<Keyframe>& keys, int seg, float s)
{
	glm::quat q0 = glm::quat_cast(keys[seg].ori);
	glm::quat q1 = glm::quat_cast(keys[seg + 1].ori);
	float c = glm::dot(q0, q1);
	if (c < 0.0f) { q1 = -q1; c = -c; }
	if (c > 1.0f) c = 1.0f;
	float theta = acosf(c);
	glm::quat q;
	if (theta < 0.001f) q = glm::normalize((1 - s) * q0 + s * q1);
	else q = (sinf((1 - s) * theta) / sinf(theta)) * q0 + (sinf(s * theta) / sinf(theta)) * q1;
	return glm::mat3_cast(q);
}

void idle(void)
{
	DWORD now = timeGetTime();
	float dt = (float)(now - g_PrevTime) / 1000.0f;
	g_PrevTime = now;
	if (dt > 0.1f) dt = 0.1f;
	g_Time += dt;
	float endTime = keyframes[keyframes.size() - 1].time;
	if (g_Time >= endTime) g_Time = fmodf(g_Time, endTime);
	glutPostRedisplay();
}

void display(void)
{
	glClearColor(0.1f, 0.1f, 0.15f, 1.0f);
	glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
	glEnable(GL_DEPTH_TEST);
	ApplyCamera(640, 480);
	DrawKeyMarkers(keyframes);

	int seg = 0;
	int last = (int)keyframes.size() - 2;
	while (seg < last && g_Time >= keyframes[seg + 1].time) seg++;
	float s = (g_Time - keyframes[seg].time) / (keyframes[seg + 1].time - keyframes[seg].time);
	if (s > 1.0f) s = 1.0f;

	glm::vec3 pos;
	switch (g_PosMode) {
	case 1: pos = InterpolatePositionHermite(keyframes, seg, s); break;
	case 2: pos = InterpolatePositionBezier(keyframes, seg, s); break;
	case 3: pos = InterpolatePositionBSpline(keyframes, seg, s); break;
	default: pos = InterpolatePositionLinear(keyframes, seg, s); break;
	}
	glm::mat3 ori = g_OriMode ? InterpolateOrientationSlerp(keyframes, seg, s) : InterpolateOrientationEuler(keyframes, seg, s);

	GLfloat m[16] = {
		ori[0][0], ori[0][1], ori[0][2], 0,
		ori[1][0], ori[1][1], ori[1][2], 0,
		ori[2][0], ori[2][1], ori[2][2], 0,
		pos.x, pos.y, pos.z, 1 };
	glPushMatrix();
	glMultMatrixf(m);
	DrawModel();
	glPopMatrix();
	glutSwapBuffers();
}

void keyboard(unsigned char key, int x, int y)
{
	switch (key) {
	case '1': g_PosMode = 0; break;
	case '2': g_PosMode = 1; break;
	case '3': g_PosMode = 2; break;
	case '4': g_PosMode = 3; break;
	case 'e': g_OriMode = 0; break;
	case 'q': g_OriMode = 1; break;
	case '\033': exit(0); break;
	}
}

int _tmain(int argc, _TCHAR* argv[])
{
	glutInit(&argc, argv);
	glutInitDisplayMode(GLUT_RGBA | GLUT_DOUBLE | GLUT_DEPTH);
	glutInitWindowSize(640, 480);
	glutCreateWindow("キーフレームアニメーション");
	InitKeyframes();
	glutDisplayFunc(display);
	glutIdleFunc(idle);
	glutKeyboardFunc(keyboard);
	g_PrevTime = timeGetTime();
	glutMainLoop();
	return 0;
}
