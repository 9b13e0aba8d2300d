// Wraps both ways, but the second branch subtracts 2 pi instead of adding it: a step
// of -310 degrees becomes -670, almost two turns the wrong way.
glm::mat3 InterpolateOrientationEuler(const std::vector<Keyframe>& keys, int seg, float s) {
    float yaw0, pitch0, roll0, yaw1, pitch1, roll1;
    ConvMatToEuler(keys[seg].ori, yaw0, pitch0, roll0);
    ConvMatToEuler(keys[seg + 1].ori, yaw1, pitch1, roll1);
    float dyaw = yaw1 - yaw0;
    if (dyaw > glm::pi<float>()) dyaw -= 2 * glm::pi<float>();
    else if (dyaw < -glm::pi<float>()) dyaw -= 2 * glm::pi<float>();
    return ConvEulerToMat(yaw0 + s * dyaw, pitch0 + s * (pitch1 - pitch0), roll0 + s * (roll1 - roll0));
}
