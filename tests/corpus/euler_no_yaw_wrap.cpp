glm::mat3 InterpolateOrientationEuler(const std::vector<Keyframe>& keys, int seg, float s) {
    float y0, p0, r0, y1, p1, r1;
    ConvMatToEuler(keys[seg].ori, y0, p0, r0);
    ConvMatToEuler(keys[seg + 1].ori, y1, p1, r1);
    return ConvEulerToMat(y0 + s * (y1 - y0), p0 + s * (p1 - p0), r0 + s * (r1 - r0));
}
