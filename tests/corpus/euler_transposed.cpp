// Reads R02 as m[0][2]: the transpose.
void ConvMatToEuler(const glm::mat3& m, float& yaw, float& pitch, float& roll) {
    yaw = std::atan2(m[0][2], m[2][2]);
    pitch = std::asin(glm::clamp(-m[1][2], -1.0f, 1.0f));
    roll = std::atan2(m[1][0], m[1][1]);
}
