glm::mat3 InterpolateOrientationSlerp(const std::vector<Keyframe>& keys, int seg, float s) {
    glm::quat q0 = glm::quat_cast(keys[seg].ori), q1 = glm::quat_cast(keys[seg + 1].ori);
    return glm::mat3_cast(glm::slerp(q1, q0, s));
}
