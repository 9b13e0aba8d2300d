// Playback correct, with the first clock reading taken at the first idle call: one frame
// behind for ever, which is not a mistake (the animation advances by the clock's time).
void Idle() {
    static int last = glutGet(GLUT_ELAPSED_TIME);  // first reading at the first idle call
    const int now = glutGet(GLUT_ELAPSED_TIME);
    double dt = (now - last) / 1000.0;
    last = now;
    if (dt > 0.1) dt = 0.1;
    animation_time += float(dt);
    const float end_time = keyframes.back().time;
    if (animation_time >= end_time) animation_time = std::fmod(animation_time, end_time);
    glutPostRedisplay();
}
