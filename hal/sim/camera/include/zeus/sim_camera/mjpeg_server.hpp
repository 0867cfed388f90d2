// MJPEG over HTTP (multipart/x-mixed-replace, what many IP cameras speak) on 127.0.0.1: any GET
// gets the stream; each frame goes to every connected viewer. Non-blocking accept, driven by
// the owner; a viewer that stalls for a second is dropped rather than stalling the others.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace zeus::sim_camera {

class MjpegServer {
 public:
  // port 0 = a free one. Throws hal::ConfigError "127.0.0.1:PORT: why" when it cannot listen.
  explicit MjpegServer(std::uint16_t port);
  ~MjpegServer();
  MjpegServer(const MjpegServer&) = delete;
  MjpegServer& operator=(const MjpegServer&) = delete;

  int fd() const { return listener_; }
  std::uint16_t port() const { return port_; }
  std::string url() const;
  // Accepts viewers waiting now (waits up to timeout_ms for the first); returns how many came.
  int accept_viewers(int timeout_ms = 0);
  // Sends one JPEG to every viewer; drops those gone.
  void send_frame(std::span<const std::uint8_t> jpeg);
  std::size_t viewers() const { return clients_.size(); }

 private:
  int listener_ = -1;
  std::uint16_t port_ = 0;
  std::vector<int> clients_;
};

}  // namespace zeus::sim_camera
