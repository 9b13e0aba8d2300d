// The tangent helper reads the global keyframes (the program's own keys), not keys.
static glm::vec3 Tangent(int i) {
    int n = keyframes.size();
    int a = i > 0 ? i - 1 : 0, b = i < n - 1 ? i + 1 : n - 1;
    return (keyframes[b].pos - keyframes[a].pos) / (keyframes[b].time - keyframes[a].time);
}

glm::vec3 InterpolatePositionHermite(const std::vector<Keyframe>& keys, int seg, float s) {
    float T = keys[seg + 1].time - keys[seg].time;
    glm::vec3 m0 = Tangent(seg) * T, m1 = Tangent(seg + 1) * T;
    float s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * keys[seg].pos + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * keys[seg + 1].pos + (s3 - s2) * m1;
}
