// The bench's end of zeus-sim's control socket (JSON lines, docs/sim.md): one request, one
// reply line, each bounded by a timeout so a stalled simulator never stalls the live view.
#pragma once

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace zeus::bench {

class SimControl {
 public:
  explicit SimControl(std::filesystem::path socket) : path_(std::move(socket)) {}
  ~SimControl();
  SimControl(const SimControl&) = delete;
  SimControl& operator=(const SimControl&) = delete;

  // The reply to `request`, or nullopt (with why()) when the simulator cannot be reached, does
  // not answer within `timeout` or answers with something that is not JSON. Reconnects on the
  // next call after a failure.
  std::optional<nlohmann::json> request(const nlohmann::json& request,
                                        std::chrono::milliseconds timeout);
  const std::string& why() const { return why_; }

 private:
  bool connect();
  void drop();
  std::filesystem::path path_;
  int fd_ = -1;
  std::string buffer_;
  std::string why_;
};

}  // namespace zeus::bench
