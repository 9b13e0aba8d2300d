// The step after a stall is not clamped.
void Idle() {
    const double now = GetElapsedSeconds();
    double dt = now - previous_time;
    previous_time = now;
    animation_time += float(dt);
    const float end_time = keyframes.back().time;
    if (animation_time >= end_time) animation_time = std::fmod(animation_time, end_time);
    glutPostRedisplay();
}
