// Waits in Idle for the animation to reach the next key, a loop whose variable never
// changes inside it: the program freezes on its first frame.
void Idle() {
    const float end_time = keyframes.back().time;
    float target = animation_time + 0.5f;
    while (animation_time < target) {
        if (target > end_time) target = end_time;
    }
    glutPostRedisplay();
}
