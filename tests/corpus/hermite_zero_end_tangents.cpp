// Zero tangents at the first and last keys.
glm::vec3 InterpolatePositionHermite(const std::vector<Keyframe>& keys, int seg, float s) {
    int n = keys.size();
    float T = keys[seg + 1].time - keys[seg].time;
    glm::vec3 m0(0.0f), m1(0.0f);
    if (seg > 0) m0 = T * (keys[seg + 1].pos - keys[seg - 1].pos) / (keys[seg + 1].time - keys[seg - 1].time);
    if (seg + 2 < n) m1 = T * (keys[seg + 2].pos - keys[seg].pos) / (keys[seg + 2].time - keys[seg].time);
    float s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * keys[seg].pos + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * keys[seg + 1].pos + (s3 - s2) * m1;
}
