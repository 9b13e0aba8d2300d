// Clamps in the wrong unit: "0.1" thought of in milliseconds, so the step is cut to 0.1 ms.
void Idle() {
    const double now = glutGet(GLUT_ELAPSED_TIME) / 1000.0;
    static double last = now;
    double dt = now - last;
    last = now;
    const double max_step = 0.1 / 1000.0;
    if (dt > max_step) dt = max_step;
    animation_time += float(dt);
    const float end_time = keyframes.back().time;
    if (animation_time >= end_time) animation_time = std::fmod(animation_time, end_time);
    glutPostRedisplay();
}
