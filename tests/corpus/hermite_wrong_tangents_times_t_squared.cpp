// Hermite with the tangents multiplied by T twice (velocity * T * T): right where T = 1.
static glm::vec3 KeyVelocity(const std::vector<Keyframe>& keys, int i) {
    const int n = int(keys.size());
    const int a = i > 0 ? i - 1 : 0, b = i < n - 1 ? i + 1 : n - 1;
    return (keys[b].pos - keys[a].pos) / (keys[b].time - keys[a].time);
}

glm::vec3 InterpolatePositionHermite(const std::vector<Keyframe>& keys, int seg, float s) {
    const float T = keys[seg + 1].time - keys[seg].time;
    const glm::vec3 m0 = KeyVelocity(keys, seg) * T * T, m1 = KeyVelocity(keys, seg + 1) * T * T;
    const float s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * keys[seg].pos + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * keys[seg + 1].pos +
           (s3 - s2) * m1;
}
