// Hermite whose last key gets a zero tangent (the one-sided difference at the end forgotten).
glm::vec3 InterpolatePositionHermite(const std::vector<Keyframe>& keys, int seg, float s) {
    const int n = int(keys.size());
    auto velocity = [&](int i) {
        if (i == n - 1) return glm::vec3(0.0f);
        const int a = i > 0 ? i - 1 : 0;
        return (keys[i + 1].pos - keys[a].pos) / (keys[i + 1].time - keys[a].time);
    };
    const float T = keys[seg + 1].time - keys[seg].time;
    const glm::vec3 m0 = velocity(seg) * T, m1 = velocity(seg + 1) * T;
    const float s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * keys[seg].pos + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * keys[seg + 1].pos +
           (s3 - s2) * m1;
}
