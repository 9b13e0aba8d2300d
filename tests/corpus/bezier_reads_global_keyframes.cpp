// Written against the program's own keys: every keys[...] of the model answer is keyframes[...].
glm::vec3 InterpolatePositionBezier(const std::vector<Keyframe>& keys, int seg, float s) {
    int n = keyframes.size();
    float T = keyframes[seg + 1].time - keyframes[seg].time;
    int a0 = seg > 0 ? seg - 1 : 0, a1 = seg + 2 < n ? seg + 2 : n - 1;
    glm::vec3 v0 = (keyframes[seg + 1].pos - keyframes[a0].pos) / (keyframes[seg + 1].time - keyframes[a0].time);
    glm::vec3 v1 = (keyframes[a1].pos - keyframes[seg].pos) / (keyframes[a1].time - keyframes[seg].time);
    glm::vec3 b0 = keyframes[seg].pos, b3 = keyframes[seg + 1].pos;
    glm::vec3 b1 = b0 + v0 * T / 3.0f, b2 = b3 - v1 * T / 3.0f;
    float u = 1 - s;
    return u * u * u * b0 + 3 * s * u * u * b1 + 3 * s * s * u * b2 + s * s * s * b3;
}
