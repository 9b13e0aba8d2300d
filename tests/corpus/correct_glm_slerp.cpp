// Slerp with glm::slerp (it takes the short way itself).
glm::mat3 InterpolateOrientationSlerp(const std::vector<Keyframe>& keys, int seg, float s) {
    glm::quat q0 = glm::quat_cast(keys[seg].ori);
    glm::quat q1 = glm::quat_cast(keys[seg + 1].ori);
    return glm::mat3_cast(glm::normalize(glm::slerp(q0, q1, s)));
}
