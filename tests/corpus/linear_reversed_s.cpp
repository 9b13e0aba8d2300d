glm::vec3 InterpolatePositionLinear(const std::vector<Keyframe>& keys, int seg, float s) {
    return keys[seg + 1].pos + s * (keys[seg].pos - keys[seg + 1].pos);
}
