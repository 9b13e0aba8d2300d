// Blends the quaternions but never normalises: mat3_cast of a short quaternion is no rotation.
glm::mat3 InterpolateOrientationSlerp(const std::vector<Keyframe>& keys, int seg, float s) {
    glm::quat q0 = glm::quat_cast(keys[seg].ori), q1 = glm::quat_cast(keys[seg + 1].ori);
    if (glm::dot(q0, q1) < 0) q1 = -q1;
    return glm::mat3_cast(q0 * (1 - s) + q1 * s);
}
