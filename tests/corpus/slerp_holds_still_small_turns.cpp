// Gives up on small turns: when the quaternions are nearly equal (dot above 0.99, a turn
// under about 16 degrees) it returns the first key, so the plane holds still, then snaps.
glm::mat3 InterpolateOrientationSlerp(const std::vector<Keyframe>& keys, int seg, float s) {
    glm::quat q0 = glm::quat_cast(keys[seg].ori), q1 = glm::quat_cast(keys[seg + 1].ori);
    float d = glm::dot(q0, q1);
    if (d < 0) {
        q1 = -q1;
        d = -d;
    }
    if (d > 0.99f) return keys[seg].ori;
    const float theta = std::acos(d);
    return glm::mat3_cast((std::sin((1 - s) * theta) * q0 + std::sin(s * theta) * q1) / std::sin(theta));
}
