// 行列の形で書いたエルミートとBスプライン、ベジェはド・カステリョで。
static glm::vec3 Speed(const std::vector<Keyframe>& kf, int idx) {
    int count = (int)kf.size();
    int lo = idx == 0 ? 0 : idx - 1, hi = idx == count - 1 ? count - 1 : idx + 1;
    return (kf[hi].pos - kf[lo].pos) / (kf[hi].time - kf[lo].time);
}

glm::vec3 InterpolatePositionHermite(const std::vector<Keyframe>& keys, int seg, float s) {
    glm::mat4 M(2, -2, 1, 1,  -3, 3, -2, -1,  0, 0, 1, 0,  1, 0, 0, 0);
    float dur = keys[seg + 1].time - keys[seg].time;
    glm::vec4 coef = M * glm::vec4(s * s * s, s * s, s, 1);
    return coef[0] * keys[seg].pos + coef[1] * keys[seg + 1].pos + coef[2] * Speed(keys, seg) * dur + coef[3] * Speed(keys, seg + 1) * dur;
}

glm::vec3 InterpolatePositionBezier(const std::vector<Keyframe>& keys, int seg, float s) {
    float dur = keys[seg + 1].time - keys[seg].time;
    glm::vec3 cp[4] = {keys[seg].pos, keys[seg].pos + Speed(keys, seg) * dur / 3.0f,
                       keys[seg + 1].pos - Speed(keys, seg + 1) * dur / 3.0f, keys[seg + 1].pos};
    for (int lv = 3; lv > 0; --lv)
        for (int j = 0; j < lv; ++j) cp[j] = glm::mix(cp[j], cp[j + 1], s);
    return cp[0];
}

glm::vec3 InterpolatePositionBSpline(const std::vector<Keyframe>& keys, int seg, float s) {
    glm::mat4 M(-1, 3, -3, 1,  3, -6, 3, 0,  -3, 0, 3, 0,  1, 4, 1, 0);
    int count = (int)keys.size();
    glm::vec3 ctrl[4];
    for (int k = 0; k < 4; ++k) ctrl[k] = keys[std::min(std::max(seg - 1 + k, 0), count - 1)].pos;
    glm::vec4 coef = M * glm::vec4(s * s * s, s * s, s, 1) / 6.0f;
    return coef[0] * ctrl[0] + coef[1] * ctrl[1] + coef[2] * ctrl[2] + coef[3] * ctrl[3];
}

// 指数・対数の形の slerp
glm::mat3 InterpolateOrientationSlerp(const std::vector<Keyframe>& keys, int seg, float s) {
    glm::quat a = glm::quat_cast(keys[seg].ori);
    glm::quat b = glm::quat_cast(keys[seg + 1].ori);
    glm::quat d = glm::inverse(a) * b;
    if (d.w < 0) d = -d;
    float h = std::acos(glm::clamp(d.w, -1.0f, 1.0f));
    float sh = std::sin(h);
    if (sh < 1e-6f) return glm::mat3_cast(a);
    glm::vec3 ax = glm::vec3(d.x, d.y, d.z) / sh;
    return glm::mat3_cast(glm::normalize(a * glm::angleAxis(2.0f * h * s, ax)));
}
