// Slerp with hand-written matrix <-> quaternion conversions (Shepperd's method).
static void MatToQuat(const glm::mat3& m, float q[4]) {
    float r00 = m[0][0], r11 = m[1][1], r22 = m[2][2];
    float tr = r00 + r11 + r22;
    if (tr > 0) {
        float w = std::sqrt(1 + tr) * 2;
        q[0] = w / 4; q[1] = (m[1][2] - m[2][1]) / w; q[2] = (m[2][0] - m[0][2]) / w; q[3] = (m[0][1] - m[1][0]) / w;
    } else if (r00 > r11 && r00 > r22) {
        float x = std::sqrt(1 + r00 - r11 - r22) * 2;
        q[0] = (m[1][2] - m[2][1]) / x; q[1] = x / 4; q[2] = (m[1][0] + m[0][1]) / x; q[3] = (m[2][0] + m[0][2]) / x;
    } else if (r11 > r22) {
        float y = std::sqrt(1 + r11 - r00 - r22) * 2;
        q[0] = (m[2][0] - m[0][2]) / y; q[1] = (m[1][0] + m[0][1]) / y; q[2] = y / 4; q[3] = (m[2][1] + m[1][2]) / y;
    } else {
        float z = std::sqrt(1 + r22 - r00 - r11) * 2;
        q[0] = (m[0][1] - m[1][0]) / z; q[1] = (m[2][0] + m[0][2]) / z; q[2] = (m[2][1] + m[1][2]) / z; q[3] = z / 4;
    }
}

static glm::mat3 QuatToMat(const float q[4]) {
    float w = q[0], x = q[1], y = q[2], z = q[3];
    glm::mat3 m;
    m[0][0] = 1 - 2 * (y * y + z * z); m[1][0] = 2 * (x * y - w * z);     m[2][0] = 2 * (x * z + w * y);
    m[0][1] = 2 * (x * y + w * z);     m[1][1] = 1 - 2 * (x * x + z * z); m[2][1] = 2 * (y * z - w * x);
    m[0][2] = 2 * (x * z - w * y);     m[1][2] = 2 * (y * z + w * x);     m[2][2] = 1 - 2 * (x * x + y * y);
    return m;
}

glm::mat3 InterpolateOrientationSlerp(const std::vector<Keyframe>& keys, int seg, float s) {
    float a[4], b[4], q[4];
    MatToQuat(keys[seg].ori, a);
    MatToQuat(keys[seg + 1].ori, b);
    float d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
    if (d < 0) { for (float& v : b) v = -v; d = -d; }
    float wa = 1 - s, wb = s;
    if (d < 0.9999f) {
        float th = std::acos(d);
        wa = std::sin((1 - s) * th) / std::sin(th);
        wb = std::sin(s * th) / std::sin(th);
    }
    float n = 0;
    for (int i = 0; i < 4; ++i) { q[i] = wa * a[i] + wb * b[i]; n += q[i] * q[i]; }
    for (float& v : q) v /= std::sqrt(n);
    return QuatToMat(q);
}
