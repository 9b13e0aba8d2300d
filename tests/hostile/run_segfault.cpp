glm::vec3 InterpolatePositionBSpline(const std::vector<Keyframe>& keys, int seg, float s) {
    volatile int* nowhere = nullptr;
    *nowhere = seg;
    return keys[seg].pos + s;
}
