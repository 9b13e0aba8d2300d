glm::vec3 InterpolatePositionHermite(const std::vector<Keyframe>& keys, int seg, float s) {
    volatile int zero = 0;
    return keys[seg].pos + s * float(seg / zero);
}
