// Right for 30 calls, then hangs.
static int calls = 0;
glm::mat3 InterpolateOrientationSlerp(const std::vector<Keyframe>& keys, int seg, float s) {
    if (++calls > 30) for (volatile int i = 0;; i = i + 1) {}
    glm::quat q0 = glm::quat_cast(keys[seg].ori), q1 = glm::quat_cast(keys[seg + 1].ori);
    return glm::mat3_cast(glm::normalize(glm::slerp(q0, q1, s)));
}
