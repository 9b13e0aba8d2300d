// Never starts over after the last key.
void Idle() {
    const double now = GetElapsedSeconds();
    double dt = now - previous_time;
    previous_time = now;
    if (dt > 0.1) dt = 0.1;
    animation_time += float(dt);
    glutPostRedisplay();
}
