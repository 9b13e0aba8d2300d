// Slerp "fixed" with the quaternion conjugate (glm::conjugate) where the lecture's 共役解 is -q.
glm::mat3 InterpolateOrientationSlerp(const std::vector<Keyframe>& keys, int seg, float s) {
    glm::quat q0 = glm::quat_cast(keys[seg].ori);
    glm::quat q1 = glm::quat_cast(keys[seg + 1].ori);
    if (glm::dot(q0, q1) < 0.0f) {
        q1 = glm::conjugate(q1);  // 共役
    }
    return glm::mat3_cast(glm::normalize(glm::slerp(q0, q1, s)));
}
