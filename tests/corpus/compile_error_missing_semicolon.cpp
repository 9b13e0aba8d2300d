glm::vec3 InterpolatePositionHermite(const std::vector<Keyframe>& keys, int seg, float s) {
    float T = keys[seg + 1].time - keys[seg].time
    return keys[seg].pos + s * T;
}
