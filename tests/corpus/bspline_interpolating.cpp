// A Catmull-Rom spline through the keys instead of the B-spline.
glm::vec3 InterpolatePositionBSpline(const std::vector<Keyframe>& keys, int seg, float s) {
    int n = keys.size();
    glm::vec3 p0 = keys[std::max(seg - 1, 0)].pos, p1 = keys[seg].pos, p2 = keys[seg + 1].pos;
    glm::vec3 p3 = keys[std::min(seg + 2, n - 1)].pos;
    glm::vec3 m1 = (p2 - p0) / float(seg + 1 - std::max(seg - 1, 0)), m2 = (p3 - p1) / float(std::min(seg + 2, n - 1) - seg);
    float s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * p1 + (s3 - 2 * s2 + s) * m1 + (-2 * s3 + 3 * s2) * p2 + (s3 - s2) * m2;
}
