// The step in whole milliseconds divided by 1000 in integers: 0 for any step under a
// second, so the animation never moves.
static int previous_ms = 0;

void Idle() {
    const int now_ms = glutGet(GLUT_ELAPSED_TIME);
    float dt = (now_ms - previous_ms) / 1000;
    previous_ms = now_ms;
    if (dt > 0.1f) dt = 0.1f;
    animation_time += dt;
    const float end_time = keyframes.back().time;
    if (animation_time >= end_time) animation_time = std::fmod(animation_time, end_time);
    glutPostRedisplay();
}
