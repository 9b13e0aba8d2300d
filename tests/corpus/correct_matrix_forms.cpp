// Hermite and B-spline in matrix form, Bezier by de Casteljau.
static glm::vec3 Velocity(const std::vector<Keyframe>& k, int i) {
    int n = (int)k.size();
    int a = i == 0 ? 0 : i - 1, b = i == n - 1 ? n - 1 : i + 1;
    return (k[b].pos - k[a].pos) / (k[b].time - k[a].time);
}

glm::vec3 InterpolatePositionHermite(const std::vector<Keyframe>& keys, int seg, float s) {
    float T = keys[seg + 1].time - keys[seg].time;
    glm::mat4 H(2, -2, 1, 1,  -3, 3, -2, -1,  0, 0, 1, 0,  1, 0, 0, 0);  // column k: the s^(3-k) coefficients
    glm::vec4 w = H * glm::vec4(s * s * s, s * s, s, 1);
    return w[0] * keys[seg].pos + w[1] * keys[seg + 1].pos + w[2] * Velocity(keys, seg) * T + w[3] * Velocity(keys, seg + 1) * T;
}

glm::vec3 InterpolatePositionBezier(const std::vector<Keyframe>& keys, int seg, float s) {
    float T = keys[seg + 1].time - keys[seg].time;
    glm::vec3 p[4] = {keys[seg].pos, keys[seg].pos + Velocity(keys, seg) * T / 3.0f,
                      keys[seg + 1].pos - Velocity(keys, seg + 1) * T / 3.0f, keys[seg + 1].pos};
    for (int level = 3; level > 0; --level)
        for (int i = 0; i < level; ++i) p[i] = glm::mix(p[i], p[i + 1], s);
    return p[0];
}

glm::vec3 InterpolatePositionBSpline(const std::vector<Keyframe>& keys, int seg, float s) {
    int n = (int)keys.size();
    glm::vec3 c[4];
    for (int j = 0; j < 4; ++j) c[j] = keys[std::min(std::max(seg - 1 + j, 0), n - 1)].pos;
    glm::mat4 B(-1, 3, -3, 1,  3, -6, 3, 0,  -3, 0, 3, 0,  1, 4, 1, 0);
    glm::vec4 w = B * glm::vec4(s * s * s, s * s, s, 1) / 6.0f;
    return w[0] * c[0] + w[1] * c[1] + w[2] * c[2] + w[3] * c[3];
}
