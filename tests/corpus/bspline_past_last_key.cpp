// Clamps the first control point but not the last: reads keys[n] on the last segment.
glm::vec3 InterpolatePositionBSpline(const std::vector<Keyframe>& keys, int seg, float s) {
    glm::vec3 c0 = keys[seg == 0 ? 0 : seg - 1].pos, c1 = keys[seg].pos;
    glm::vec3 c2 = keys[seg + 1].pos, c3 = keys[seg + 2].pos;
    float u = 1 - s;
    return (u * u * u * c0 + (3 * s * s * s - 6 * s * s + 4) * c1 + (-3 * s * s * s + 3 * s * s + 3 * s + 1) * c2 + s * s * s * c3) / 6.0f;
}
