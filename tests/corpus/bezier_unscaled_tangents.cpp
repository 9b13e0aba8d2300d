glm::vec3 InterpolatePositionBezier(const std::vector<Keyframe>& keys, int seg, float s) {
    int n = keys.size();
    int a0 = seg > 0 ? seg - 1 : 0, b1 = seg + 2 < n ? seg + 2 : n - 1;
    glm::vec3 v0 = (keys[seg + 1].pos - keys[a0].pos) / (keys[seg + 1].time - keys[a0].time);
    glm::vec3 v1 = (keys[b1].pos - keys[seg].pos) / (keys[b1].time - keys[seg].time);
    glm::vec3 b0 = keys[seg].pos, b3 = keys[seg + 1].pos, c1 = b0 + v0 / 3.0f, c2 = b3 - v1 / 3.0f;
    float u = 1 - s;
    return u * u * u * b0 + 3 * s * u * u * c1 + 3 * s * s * u * c2 + s * s * s * b3;
}
