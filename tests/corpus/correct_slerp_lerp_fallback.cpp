// A correct slerp whose fallback to normalised lerp starts earlier (dot above 0.999, turns
// under about 5 degrees), where nlerp is still right to far below the tolerance.
glm::mat3 InterpolateOrientationSlerp(const std::vector<Keyframe>& keys, int seg, float s) {
    glm::quat q0 = glm::quat_cast(keys[seg].ori), q1 = glm::quat_cast(keys[seg + 1].ori);
    float d = glm::dot(q0, q1);
    if (d < 0) {
        q1 = -q1;
        d = -d;
    }
    if (d > 0.999f) return glm::mat3_cast(glm::normalize(q0 * (1 - s) + q1 * s));
    const float theta = std::acos(d);
    return glm::mat3_cast((std::sin((1 - s) * theta) * q0 + std::sin(s * theta) * q1) / std::sin(theta));
}
