// Runs from the next key back to this one.
glm::vec3 InterpolatePositionHermite(const std::vector<Keyframe>& keys, int seg, float s) {
    int n = keys.size();
    float T = keys[seg + 1].time - keys[seg].time;
    int a0 = seg > 0 ? seg - 1 : 0, b1 = seg + 2 < n ? seg + 2 : n - 1;
    glm::vec3 m0 = T * (keys[seg + 1].pos - keys[a0].pos) / (keys[seg + 1].time - keys[a0].time);
    glm::vec3 m1 = T * (keys[b1].pos - keys[seg].pos) / (keys[b1].time - keys[seg].time);
    float u = 1 - s, u2 = u * u, u3 = u2 * u;
    return (2 * u3 - 3 * u2 + 1) * keys[seg].pos + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * keys[seg + 1].pos + (u3 - u2) * m1;
}
