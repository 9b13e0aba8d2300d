glm::mat3 InterpolateOrientationSlerp(const std::vector<Keyframe>& keys, int seg, float s) {
    return (1 - s) * keys[seg].ori + s * keys[seg + 1].ori;
}
