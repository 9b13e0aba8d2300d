// keyframe_framework.cpp: the framework behind keyframe.h (clock, camera, model drawing).
// フレームワークの実装。編集不要です。 Do not edit.
#include "keyframe.h"
#include "model_mesh.h"

#include <GL/glut.h>

#include <cstdio>

std::vector<Keyframe> keyframes;

// Hooks that kfgrade's offscreen harness defines to see what is drawn; in the
// interactive program they are absent (weak symbols resolve to null).
extern "C" void kf_on_camera_applied() __attribute__((weak));
extern "C" void kf_on_model_drawn() __attribute__((weak));

double GetElapsedSeconds() { return glutGet(GLUT_ELAPSED_TIME) / 1000.0; }

void ApplyCamera(int window_width, int window_height) {
    glViewport(0, 0, window_width, window_height);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    gluPerspective(45.0, window_height > 0 ? double(window_width) / window_height : 1.0, 0.1, 100.0);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    gluLookAt(0.0, 4.0, 12.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    if (kf_on_camera_applied) kf_on_camera_applied();
}

void DrawModel() {
    if (kf_on_model_drawn) kf_on_model_drawn();
    glBegin(GL_TRIANGLES);
    for (int f = 0; f < int(sizeof(kModelFaces) / sizeof(kModelFaces[0])); ++f) {
        glColor3fv(kModelFaceColors[f]);
        for (int k = 0; k < 3; ++k) glVertex3fv(kModelVertices[kModelFaces[f][k]]);
    }
    glEnd();
}

void DrawKeyMarkers(const std::vector<Keyframe>& keys) {
    glPointSize(10.0f);
    glColor3f(1.0f, 1.0f, 1.0f);
    glBegin(GL_POINTS);
    for (const Keyframe& key : keys) glVertex3fv(glm::value_ptr(key.pos));
    glEnd();
    for (size_t i = 0; i < keys.size(); ++i) {
        glRasterPos3f(keys[i].pos.x + 0.15f, keys[i].pos.y + 0.15f, keys[i].pos.z);
        char number[16];
        std::snprintf(number, sizeof number, "%zu", i);
        for (const char* c = number; *c; ++c) glutBitmapCharacter(GLUT_BITMAP_HELVETICA_18, *c);
    }
}

void DrawPath(const std::vector<glm::vec3>& points) {
    glLineWidth(2.0f);
    glColor3f(1.0f, 0.8f, 0.2f);
    glBegin(GL_LINE_STRIP);
    for (const glm::vec3& p : points) glVertex3fv(glm::value_ptr(p));
    glEnd();
}

void DrawHud(const char* const lines[], int count, int window_width, int window_height) {
    glMatrixMode(GL_PROJECTION);
    glPushMatrix();
    glLoadIdentity();
    glOrtho(0, window_width, 0, window_height, -1, 1);
    glMatrixMode(GL_MODELVIEW);
    glPushMatrix();
    glLoadIdentity();
    glDisable(GL_DEPTH_TEST);
    glColor3f(1.0f, 1.0f, 1.0f);
    for (int i = 0; i < count; ++i) {
        glRasterPos2i(10, window_height - 24 - 22 * i);
        for (const char* c = lines[i]; *c; ++c) glutBitmapCharacter(GLUT_BITMAP_HELVETICA_18, *c);
    }
    glEnable(GL_DEPTH_TEST);
    glPopMatrix();
    glMatrixMode(GL_PROJECTION);
    glPopMatrix();
    glMatrixMode(GL_MODELVIEW);
}
