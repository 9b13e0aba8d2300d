#include <unistd.h>
glm::vec3 InterpolatePositionHermite(const std::vector<Keyframe>& keys, int seg, float s) {
    sleep(100);
    return keys[seg].pos + s * (keys[seg + 1].pos - keys[seg].pos);
}
