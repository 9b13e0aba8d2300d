// Playback correct, driven by glutTimerFunc (re-armed every tick) instead of the idle callback.
void Tick(int) {
    Idle();
    glutTimerFunc(16, Tick, 0);
}

int main(int argc, char** argv) {
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_RGBA | GLUT_DOUBLE | GLUT_DEPTH);
    glutInitWindowSize(window_width, window_height);
    glutCreateWindow("Keyframe animation");
    InitKeyframes();
    glutDisplayFunc(Display);
    glutReshapeFunc(Reshape);
    glutTimerFunc(16, Tick, 0);
    glutKeyboardFunc(Keyboard);
    previous_time = GetElapsedSeconds();
    glutMainLoop();
    return 0;
}
