#include <cstdlib>
glm::mat3 InterpolateOrientationSlerp(const std::vector<Keyframe>& keys, int seg, float s) {
    if (s > 0.5f) std::abort();
    return keys[seg].ori;
}
