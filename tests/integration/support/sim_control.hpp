// The vehicle simulator's JSON-line control channel (a UNIX socket, see docs/vehicle.md):
// fault injection and ground truth for the integration tests.
#pragma once

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace zeus::itest {

class SimControl {
 public:
  // Connects, retrying until the simulator has created its socket or the timeout passes.
  SimControl(const std::filesystem::path& socket_path, std::chrono::milliseconds timeout);
  ~SimControl();
  SimControl(const SimControl&) = delete;
  SimControl& operator=(const SimControl&) = delete;

  // Sends one request, returns the reply; throws std::runtime_error on I/O failure.
  nlohmann::json request(const nlohmann::json& request);
  // {"cmd":"state"} -> the ground-truth state object.
  nlohmann::json state();

 private:
  int fd_ = -1;
  std::string buffer_;
};

}  // namespace zeus::itest
