// A passive node on the test's vbus recording every frame with its receive stamp
// (CLOCK_REALTIME, as candump), decoded against the profile's DBC on demand. This is the
// "recorded bus" the timing assertions are measured on.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "zeus/can/can_bus.hpp"
#include "zeus/dbc/model.hpp"

namespace zeus::itest {

class BusProbe {
 public:
  BusProbe(const std::string& bus_uri, std::shared_ptr<const dbc::Database> dbc);
  ~BusProbe();
  BusProbe(const BusProbe&) = delete;
  BusProbe& operator=(const BusProbe&) = delete;

  std::vector<dbc::CanFrame> frames() const;
  // How many frames are recorded, and the ones from index `first` on (cheap to poll).
  std::size_t size() const;
  std::vector<dbc::CanFrame> frames_since(std::size_t first) const;
  // Frames of message `name` after `since_wall_ns`, with the value of `signal`.
  struct Sample {
    std::int64_t stamp_ns;
    double value;
  };
  std::vector<Sample> signal(const std::string& message, const std::string& signal,
                             std::int64_t since_wall_ns = 0) const;
  const dbc::Message* message(const std::string& name) const;

 private:
  std::unique_ptr<can::CanBus> bus_;
  std::shared_ptr<const dbc::Database> dbc_;
  mutable std::mutex mutex_;
  std::vector<dbc::CanFrame> frames_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace zeus::itest
