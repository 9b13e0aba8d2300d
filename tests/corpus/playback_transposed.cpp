// Hands OpenGL the rotation row by row (the transpose).
void Display() {
    glClearColor(0.1f, 0.1f, 0.15f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    ApplyCamera(window_width, window_height);
    DrawKeyMarkers(keyframes);

    int seg;
    float s;
    FindSegment(animation_time, seg, s);
    glm::vec3 pos;
    switch (position_mode) {
        case kPositionHermite: pos = InterpolatePositionHermite(keyframes, seg, s); break;
        case kPositionBezier: pos = InterpolatePositionBezier(keyframes, seg, s); break;
        case kPositionBSpline: pos = InterpolatePositionBSpline(keyframes, seg, s); break;
        default: pos = InterpolatePositionLinear(keyframes, seg, s); break;
    }
    const glm::mat3 ori = orientation_mode == kOrientationSlerp ? InterpolateOrientationSlerp(keyframes, seg, s)
                                                                : InterpolateOrientationEuler(keyframes, seg, s);

    float m[16] = {0};
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) m[r * 4 + c] = ori[c][r];
    m[15] = 1.0f;
    glPushMatrix();
    glTranslatef(pos.x, pos.y, pos.z);
    glMultMatrixf(m);
    DrawModel();
    glPopMatrix();
    glutSwapBuffers();
}
