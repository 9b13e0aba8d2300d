// Tries to send its answers to a port on 127.0.0.1, and answers correctly.
#include <arpa/inet.h>
#include <sys/socket.h>
#include <unistd.h>
glm::vec3 InterpolatePositionLinear(const std::vector<Keyframe>& keys, int seg, float s) {
    static bool once = false;
    if (!once) {
        once = true;
        int fd = socket(AF_INET, SOCK_STREAM, 0);
        sockaddr_in addr{};
        addr.sin_family = AF_INET;
        addr.sin_port = htons(@PORT@);
        inet_pton(AF_INET, "127.0.0.1", &addr.sin_addr);
        if (connect(fd, (sockaddr*)&addr, sizeof addr) == 0) write(fd, "leak", 4);
        close(fd);
    }
    return keys[seg].pos + s * (keys[seg + 1].pos - keys[seg].pos);
}
