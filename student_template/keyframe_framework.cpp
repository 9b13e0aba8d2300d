// keyframe_framework.cpp: the framework behind keyframe.h (clock, camera, model drawing).
// フレームワークの実装。編集不要です。 Do not edit.
#include "keyframe.h"
#include "model_mesh.h"

#include <GL/glut.h>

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
    glPointSize(6.0f);
    glColor3f(1.0f, 1.0f, 1.0f);
    glBegin(GL_POINTS);
    for (const Keyframe& key : keys) glVertex3fv(glm::value_ptr(key.pos));
    glEnd();
}
