glm::vec3 InterpolatePositionBSpline(const std::vector<Keyframe>& keys, int seg, float s) {
    int n = keys.size();
    glm::vec3 c[4];
    for (int j = 0; j < 4; ++j) c[j] = keys[std::min(std::max(seg - 1 + j, 0), n - 1)].pos;
    float u = 1 - s;
    return (u * u * u * c[0] + (3 * s * s * s - 6 * s * s + 4) * c[1] + (-3 * s * s * s + 3 * s * s + 3 * s + 1) * c[2] + s * s * s * c[3]);
}
