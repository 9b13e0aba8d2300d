// Advances a fixed 1/60 s per frame, whatever the clock says.
void Idle() {
    double dt = 1.0 / 60.0;
    animation_time += float(dt);
    const float end_time = keyframes.back().time;
    if (animation_time >= end_time) animation_time = std::fmod(animation_time, end_time);
    glutPostRedisplay();
}
