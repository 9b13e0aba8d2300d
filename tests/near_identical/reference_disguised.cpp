glm::vec3 InterpolatePositionHermite(const std::vector<Keyframe>& keys, int seg, float s) {
    float sq = s * s;
    float cube = sq * s;
    float dur = keys[seg + 1].time - keys[seg].time;
    glm::vec3 tan_a = Vel(keys, seg) * dur;
    glm::vec3 tan_b = Vel(keys, seg + 1) * dur;
    glm::vec3 result = (2 * cube - 3 * sq + 1) * keys[seg].pos + (cube - 2 * sq + s) * tan_a;
    result += (-2 * cube + 3 * sq) * keys[seg + 1].pos + (cube - sq) * tan_b;
    return result;
}

static glm::vec3 Vel(const std::vector<Keyframe>& frames, int k) {
    int count = (int)frames.size();
    int lo = (k > 0) ? k - 1 : 0;
    int hi = (k < count - 1) ? k + 1 : count - 1;
    return (frames[hi].pos - frames[lo].pos) / (frames[hi].time - frames[lo].time);
}

glm::vec3 InterpolatePositionBezier(const std::vector<Keyframe>& keys, int seg, float s) {
    float dur = keys[seg + 1].time - keys[seg].time;
    glm::vec3 p0 = keys[seg].pos, p3 = keys[seg + 1].pos;
    glm::vec3 p1 = p0 + Vel(keys, seg) * dur / 3.0f;
    glm::vec3 p2 = p3 - Vel(keys, seg + 1) * dur / 3.0f;
    float r = 1.0f - s;
    return r * r * r * p0 + 3.0f * s * r * r * p1 + 3.0f * s * s * r * p2 + s * s * s * p3;
}

glm::vec3 InterpolatePositionBSpline(const std::vector<Keyframe>& keys, int seg, float s) {
    int count = (int)keys.size();
    auto ctrl = [&](int j) { return keys[glm::clamp(j, 0, count - 1)].pos; };
    float r = 1.0f - s, sq = s * s, cube = sq * s;
    glm::vec3 sum = r * r * r * ctrl(seg - 1) + (3 * cube - 6 * sq + 4) * ctrl(seg);
    sum += (-3 * cube + 3 * sq + 3 * s + 1) * ctrl(seg + 1) + cube * ctrl(seg + 2);
    return sum / 6.0f;
}

glm::mat3 InterpolateOrientationSlerp(const std::vector<Keyframe>& keys, int seg, float s) {
    glm::quat a = glm::quat_cast(keys[seg].ori);
    glm::quat b = glm::quat_cast(keys[seg + 1].ori);
    float d = glm::dot(a, b);
    if (d < 0.0f) { b = -b; d = -d; }
    glm::quat result;
    if (d <= 0.9995f) {
        float angle = std::acos(d);
        result = (std::sin((1.0f - s) * angle) * a + std::sin(s * angle) * b) / std::sin(angle);
    } else {
        result = glm::normalize(a * (1.0f - s) + b * s);
    }
    return glm::mat3_cast(glm::normalize(result));
}
