// offscreen_glut.cpp: GLUT for the harness. The student's program registers its
// callbacks here as with freeglut, but the "window" is an OSMesa buffer, the clock
// is simulated, and glutMainLoop hands control to the playback scenario.
#include <GL/glut.h>
#include <GL/osmesa.h>

#include <cstdlib>
#include <vector>

#include "harness.h"

namespace {
GlutCallbacks callbacks;
int clock_ms = 0;
OSMesaContext context = nullptr;
const int kWidth = 320, kHeight = 240;  // the window the program is told it has (and the filmstrip's frames)
std::vector<unsigned char> framebuffer(kWidth * kHeight * 4);
bool pictures = false;  // this frame is a snapshot's: drawn in full, every other into one pixel (rasterising
                        // is most of a frame's time)

bool window_created = false;  // by the program (PrepareWindow's context does not count)
}  // namespace

GlutCallbacks& RegisteredCallbacks() { return callbacks; }
// A program that waits in a loop for the clock to move within one callback reads it without
// end (the simulated clock moves only between frames): the harness is told once, after
// kClockSpin reads at one time, so that the grader can say so rather than "never returns".
static const long kClockSpin = 1000000;
static long clock_reads = 0;
void SetSimulatedClockMs(int ms) {
    clock_ms = ms;
    clock_reads = 0;
}
int SimulatedClockMs() {
    if (++clock_reads == kClockSpin) ClockSpinning();
    return clock_ms;
}
// Draw into the whole buffer for a picture, else into its first pixel.
static bool Bind() {
    return OSMesaMakeCurrent(context, framebuffer.data(), GL_UNSIGNED_BYTE, pictures ? kWidth : 1,
                             pictures ? kHeight : 1);
}

void WantPictures(bool wanted) {
    if (wanted == pictures) return;
    pictures = wanted;
    if (context) Bind();  // the viewport stays the program's (or the window's, set when the context was made)
}
bool WindowCreated() { return window_created; }
const unsigned char* Framebuffer(int& width, int& height) {
    width = kWidth;
    height = kHeight;
    return framebuffer.data();
}

// Font handles referenced by GLUT_BITMAP_* / GLUT_STROKE_*; text is not drawn.
void* glutStrokeRoman;
void* glutStrokeMonoRoman;
void* glutBitmap9By15;
void* glutBitmap8By13;
void* glutBitmapTimesRoman10;
void* glutBitmapTimesRoman24;
void* glutBitmapHelvetica10;
void* glutBitmapHelvetica12;
void* glutBitmapHelvetica18;

static void MakeContext() {
    if (!context) {
        context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
        if (!context || !Bind()) std::abort();
        glViewport(0, 0, kWidth, kHeight);  // the window's, as GLUT's own reshape sets it (not the one pixel's)
    }
}

void PrepareWindow() {
    MakeContext();
    // a frame like the sample program's, so that the state it needs is set up once here
    glEnable(GL_DEPTH_TEST);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glBegin(GL_TRIANGLES);
    glColor3f(1.0f, 1.0f, 1.0f);
    glVertex3f(0.0f, 0.0f, 0.0f);
    glVertex3f(1.0f, 0.0f, 0.0f);
    glVertex3f(0.0f, 1.0f, 0.0f);
    glEnd();
    glBegin(GL_POINTS);
    glVertex3f(0.0f, 0.0f, 0.0f);
    glEnd();
    glFinish();
    glDisable(GL_DEPTH_TEST);  // back to a new context's state
    glColor4f(1.0f, 1.0f, 1.0f, 1.0f);
}

extern "C" {
void glutInit(int*, char**) {}
void glutInitDisplayMode(unsigned int) {}
void glutInitWindowSize(int, int) {}
void glutInitWindowPosition(int, int) {}
int glutCreateWindow(const char*) {
    MakeContext();
    window_created = true;
    return 1;
}
void glutDisplayFunc(void (*fn)()) { callbacks.display = fn; }
void glutIdleFunc(void (*fn)()) { callbacks.idle = fn; }
void glutReshapeFunc(void (*fn)(int, int)) { callbacks.reshape = fn; }
void glutKeyboardFunc(void (*fn)(unsigned char, int, int)) { callbacks.keyboard = fn; }
void glutTimerFunc(unsigned int, void (*fn)(int), int value) {
    callbacks.timer = fn;
    callbacks.timer_value = value;
}
void glutSpecialFunc(void (*)(int, int, int)) {}
void glutMouseFunc(void (*)(int, int, int, int)) {}
void glutMotionFunc(void (*)(int, int)) {}
void glutPassiveMotionFunc(void (*)(int, int)) {}
void glutPostRedisplay() {}
void glutSwapBuffers() { glFinish(); }
void glutSetWindowTitle(const char*) {}
void glutFullScreen() {}
void glutReshapeWindow(int, int) {}
int glutGet(GLenum what) {
    switch (what) {
        case GLUT_ELAPSED_TIME: return SimulatedClockMs();
        case GLUT_WINDOW_WIDTH: return kWidth;
        case GLUT_WINDOW_HEIGHT: return kHeight;
        default: return 0;
    }
}
int glutGetModifiers() { return 0; }
void glutBitmapCharacter(void*, int) {}
void glutStrokeCharacter(void*, int) {}
int glutBitmapWidth(void*, int) { return 8; }
void glutSolidTeapot(double) {}
void glutWireTeapot(double) {}
void glutSolidSphere(double, int, int) {}
void glutWireSphere(double, int, int) {}
void glutSolidCube(double) {}
void glutWireCube(double) {}
void glutLeaveMainLoop() {}
void glutMainLoop() { RunPlaybackMainLoop(); }
}
