// Slerp in exp/log form: q0 (q0^-1 q1)^s, as a rotation by s times the relative angle.
glm::mat3 InterpolateOrientationSlerp(const std::vector<Keyframe>& keys, int seg, float s) {
    glm::quat q0 = glm::quat_cast(keys[seg].ori);
    glm::quat q1 = glm::quat_cast(keys[seg + 1].ori);
    glm::quat rel = glm::inverse(q0) * q1;
    if (rel.w < 0) rel = -rel;
    float half = std::acos(glm::clamp(rel.w, -1.0f, 1.0f));
    float sin_half = std::sin(half);
    if (sin_half < 1e-6f) return glm::mat3_cast(q0);
    glm::vec3 axis = glm::vec3(rel.x, rel.y, rel.z) / sin_half;
    glm::quat step = glm::angleAxis(2.0f * half * s, axis);
    return glm::mat3_cast(glm::normalize(q0 * step));
}
