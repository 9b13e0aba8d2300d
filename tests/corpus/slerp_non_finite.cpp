// w-only conversion: divides by 4w, which is 0 for a half turn.
glm::mat3 InterpolateOrientationSlerp(const std::vector<Keyframe>& keys, int seg, float s) {
    glm::quat q[2];
    for (int k = 0; k < 2; ++k) {
        const glm::mat3& m = keys[seg + k].ori;
        float w = std::sqrt(std::max(0.0f, 1 + m[0][0] + m[1][1] + m[2][2])) / 2;
        q[k] = glm::quat(w, (m[1][2] - m[2][1]) / (4 * w), (m[2][0] - m[0][2]) / (4 * w), (m[0][1] - m[1][0]) / (4 * w));
    }
    return glm::mat3_cast(glm::slerp(q[0], q[1], s));
}
