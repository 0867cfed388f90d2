// What zeusd does between SIGTERM and exit. Pure (mode and time in, action out) so the rule
// "never drop a moving car" is unit-tested: while engaged the daemon first asks the safety core
// to disengage (ENGAGED -> SAFE_STOP: ramp to standstill, hold, Park) and exits only once the
// core is back in STANDBY/FAULT, or when the configured timeout runs out.
#pragma once

#include <cstdint>
#include <optional>

#include "zeus/safety/command.hpp"
#include "zeus/safety/types.hpp"

namespace zeus::daemon {

class ShutdownSequencer {
 public:
  enum class Phase : std::uint8_t { kRunning, kStopping, kDone };

  explicit ShutdownSequencer(std::int64_t timeout_ns) : timeout_ns_(timeout_ns) {}

  // A termination signal arrived. Returns the request to inject into the safety core now
  // (disengage when engaged, disarm when armed), if any. Repeated signals change nothing.
  std::optional<safety::Request> begin(safety::Mode mode, std::int64_t now_ns);

  // Called after every step with the resulting mode. Returns true when the daemon may exit.
  bool may_exit(safety::Mode mode, std::int64_t now_ns);

  Phase phase() const { return phase_; }
  bool stopping() const { return phase_ != Phase::kRunning; }
  bool timed_out() const { return timed_out_; }
  // Requests that would put authority back in someone's hands are refused while stopping.
  static bool allowed_while_stopping(safety::Request request);

 private:
  std::int64_t timeout_ns_;
  Phase phase_ = Phase::kRunning;
  std::int64_t begun_ns_ = 0;
  bool timed_out_ = false;
};

}  // namespace zeus::daemon
