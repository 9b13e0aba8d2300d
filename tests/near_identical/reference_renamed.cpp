// 速度を求める補助関数（端では片側の差分）
static glm::vec3 TangentAt(const std::vector<Keyframe>& frames, int k) {
    const int count = int(frames.size());
    const int hi = k < count - 1 ? k + 1 : count - 1;
    const int lo = k > 0 ? k - 1 : 0;
    return (frames[hi].pos - frames[lo].pos) / (frames[hi].time - frames[lo].time);
}

// エルミート補間
glm::vec3 InterpolatePositionHermite(const std::vector<Keyframe>& keys, int seg, float s) {
    const float dur = keys[seg + 1].time - keys[seg].time;
    const glm::vec3 tan_b = TangentAt(keys, seg + 1) * dur;
    const glm::vec3 tan_a = TangentAt(keys, seg) * dur;
    const float sq = s * s, cube = sq * s;
    return (2 * cube - 3 * sq + 1) * keys[seg].pos + (cube - 2 * sq + s) * tan_a + (-2 * cube + 3 * sq) * keys[seg + 1].pos +
           (cube - sq) * tan_b;
}

// ベジェ曲線（制御点はエルミートの接線から）
glm::vec3 InterpolatePositionBezier(const std::vector<Keyframe>& keys, int seg, float s) {
    const float dur = keys[seg + 1].time - keys[seg].time;
    const glm::vec3 p3 = keys[seg + 1].pos;
    const glm::vec3 p0 = keys[seg].pos;
    const glm::vec3 p1 = p0 + TangentAt(keys, seg) * dur / 3.0f;
    const glm::vec3 p2 = p3 - TangentAt(keys, seg + 1) * dur / 3.0f;
    const float r = 1 - s;
    return r * r * r * p0 + 3 * s * r * r * p1 + 3 * s * s * r * p2 + s * s * s * p3;
}

// Bスプライン
glm::vec3 InterpolatePositionBSpline(const std::vector<Keyframe>& keys, int seg, float s) {
    const int count = int(keys.size());
    auto ctrl = [&](int j) { return keys[glm::clamp(j, 0, count - 1)].pos; };
    const float r = 1 - s, sq = s * s, cube = sq * s;
    return (r * r * r * ctrl(seg - 1) + (3 * cube - 6 * sq + 4) * ctrl(seg) + (-3 * cube + 3 * sq + 3 * s + 1) * ctrl(seg + 1) +
            cube * ctrl(seg + 2)) /
           6.0f;
}

// クォータニオンの球面線形補間
glm::mat3 InterpolateOrientationSlerp(const std::vector<Keyframe>& keys, int seg, float s) {
    glm::quat b = glm::quat_cast(keys[seg + 1].ori);
    const glm::quat a = glm::quat_cast(keys[seg].ori);
    float d = glm::dot(a, b);
    if (d < 0.0f) {
        b = -b;
        d = -d;
    }
    glm::quat result;
    if (d > 0.9995f) {
        result = glm::normalize(a * (1.0f - s) + b * s);
    } else {
        const float angle = std::acos(d);
        result = (std::sin((1.0f - s) * angle) * a + std::sin(s * angle) * b) / std::sin(angle);
    }
    return glm::mat3_cast(glm::normalize(result));
}
