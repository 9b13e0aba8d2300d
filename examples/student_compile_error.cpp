// keyframe_sample.cpp: an example submission that does not compile
// (std::sin of a double times a glm::quat: GLM multiplies a quat by a float only).
#include "keyframe.h"

glm::mat3 InterpolateOrientationSlerp(const std::vector<Keyframe>& keys, int seg, float s) {
    glm::quat q0 = glm::quat_cast(keys[seg].ori);
    glm::quat q1 = glm::quat_cast(keys[seg + 1].ori);
    double theta = std::acos(glm::dot(q0, q1));
    glm::quat q = (std::sin((1 - s) * theta) * q0 + std::sin(s * theta) * q1) / std::sin(theta);
    return glm::mat3_cast(q);
}
