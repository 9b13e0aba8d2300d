// Builds the quaternions from ori[row][col], which is the transpose in GLM.
glm::mat3 InterpolateOrientationSlerp(const std::vector<Keyframe>& keys, int seg, float s) {
    glm::quat q0 = glm::quat_cast(glm::transpose(keys[seg].ori)), q1 = glm::quat_cast(glm::transpose(keys[seg + 1].ori));
    return glm::mat3_cast(glm::normalize(glm::slerp(q0, q1, s)));
}
