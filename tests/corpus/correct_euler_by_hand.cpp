// The given Euler code rewritten by hand: own matrices, the wrap by while loops.
glm::mat3 ConvEulerToMat(float yaw, float pitch, float roll) {
    float cy = std::cos(yaw), sy = std::sin(yaw), cp = std::cos(pitch), sp = std::sin(pitch);
    float cr = std::cos(roll), sr = std::sin(roll);
    glm::mat3 ry(cy, 0, -sy, 0, 1, 0, sy, 0, cy);
    glm::mat3 rx(1, 0, 0, 0, cp, sp, 0, -sp, cp);
    glm::mat3 rz(cr, sr, 0, -sr, cr, 0, 0, 0, 1);
    return ry * rx * rz;
}

glm::mat3 InterpolateOrientationEuler(const std::vector<Keyframe>& keys, int seg, float s) {
    float a[3], b[3];
    ConvMatToEuler(keys[seg].ori, a[0], a[1], a[2]);
    ConvMatToEuler(keys[seg + 1].ori, b[0], b[1], b[2]);
    float d = b[0] - a[0];
    const float PI = 3.14159265358979f;
    while (d > PI) d -= 2 * PI;
    while (d <= -PI) d += 2 * PI;
    return ConvEulerToMat(a[0] + s * d, a[1] + s * (b[1] - a[1]), a[2] + s * (b[2] - a[2]));
}
