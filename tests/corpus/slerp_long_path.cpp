// The conjugate check is missing: no negation when the dot product is negative.
glm::mat3 InterpolateOrientationSlerp(const std::vector<Keyframe>& keys, int seg, float s) {
    glm::quat q0 = glm::quat_cast(keys[seg].ori), q1 = glm::quat_cast(keys[seg + 1].ori);
    float c = glm::dot(q0, q1);
    if (std::fabs(c) > 0.9995f) return glm::mat3_cast(glm::normalize(q0 * (1 - s) + q1 * s));
    float th = std::acos(c);
    return glm::mat3_cast(glm::normalize((std::sin((1 - s) * th) * q0 + std::sin(s * th) * q1) / std::sin(th)));
}
