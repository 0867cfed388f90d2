#include "zeus/daemon/shutdown_sequencer.hpp"

namespace zeus::daemon {

std::optional<safety::Request> ShutdownSequencer::begin(safety::Mode mode, std::int64_t now_ns) {
  if (phase_ != Phase::kRunning) return std::nullopt;
  phase_ = Phase::kStopping;
  begun_ns_ = now_ns;
  switch (mode) {
    case safety::Mode::kEngaged:
      return safety::Request::kDisengage;
    case safety::Mode::kArmed:
      return safety::Request::kDisarm;
    default:
      return std::nullopt;  // SAFE_STOP continues on its own; STANDBY/FAULT: nothing
  }
}

bool ShutdownSequencer::may_exit(safety::Mode mode, std::int64_t now_ns) {
  if (phase_ == Phase::kRunning) return false;
  if (phase_ == Phase::kDone) return true;
  const bool actuating = mode == safety::Mode::kEngaged || mode == safety::Mode::kSafeStop;
  if (!actuating && mode != safety::Mode::kArmed) {
    phase_ = Phase::kDone;
    return true;
  }
  if (now_ns - begun_ns_ >= timeout_ns_) {
    timed_out_ = true;
    phase_ = Phase::kDone;
    return true;
  }
  return false;
}

bool ShutdownSequencer::allowed_while_stopping(safety::Request request) {
  return request == safety::Request::kDisarm || request == safety::Request::kDisengage ||
         request == safety::Request::kEstop;
}

}  // namespace zeus::daemon
