// h10 and h01 swapped.
glm::vec3 InterpolatePositionHermite(const std::vector<Keyframe>& keys, int seg, float s) {
    int n = keys.size();
    float T = keys[seg + 1].time - keys[seg].time;
    int a0 = seg > 0 ? seg - 1 : 0, b1 = seg + 2 < n ? seg + 2 : n - 1;
    glm::vec3 m0 = T * (keys[seg + 1].pos - keys[a0].pos) / (keys[seg + 1].time - keys[a0].time);
    glm::vec3 m1 = T * (keys[b1].pos - keys[seg].pos) / (keys[b1].time - keys[seg].time);
    float s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * keys[seg].pos + (-2 * s3 + 3 * s2) * m0 + (s3 - 2 * s2 + s) * keys[seg + 1].pos + (s3 - s2) * m1;
}
