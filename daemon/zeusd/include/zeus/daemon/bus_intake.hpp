// What zeusd takes from its CAN bus for the safety core between two steps, besides the decoded
// feedback: the receive time of each frame on the core's clock, frames carrying one of zeusd's
// own TX ids (someone else sends them: panda's relay-malfunction check), and the worst CAN
// controller state seen. Pure: frames, clock readings and bus states in; Inputs fields out.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "zeus/can/can_bus.hpp"
#include "zeus/daemon/clock_pair.hpp"
#include "zeus/dbc/can_frame.hpp"
#include "zeus/safety/actuation.hpp"
#include "zeus/safety/types.hpp"

namespace zeus::daemon {

// A frame's receive stamp (CLOCK_REALTIME, as both CAN backends give it; 0 = unknown) on the
// monotonic clock: shifted by the clocks' offset at `now`, then clamped into
// [floor_mono_ns, now.mono_ns]. The floor is when the previous drain began — any frame in the
// queue arrived after that — so a realtime step (NTP) can make a frame look neither older
// than possible nor newer than now. Unknown stamps are `now`.
std::int64_t receive_stamp_mono(std::int64_t stamp_real_ns, ClockPair now,
                                std::int64_t floor_mono_ns);

// ISO 11898 fault confinement -> the core's view of it.
safety::BusHealth to_bus_health(can::BusState state);
// The worse of two (bus-off > passive > warning > ok).
safety::BusHealth worse(safety::BusHealth a, safety::BusHealth b);

class BusIntake {
 public:
  // `own_tx`: zeusd's TX whitelist; a received frame with one of these ids is foreign.
  explicit BusIntake(std::span<const safety::TxMessage> own_tx);

  // Start of a drain: reads of the clocks for the stamps of the frames that follow.
  void begin_drain(ClockPair now);
  // One received frame (any kind): its receive stamp on the monotonic clock; counts it when it
  // carries one of our TX ids.
  std::int64_t on_frame(const dbc::CanFrame& frame);
  // The controller state after a receive (error frames are consumed inside receive()).
  void on_bus_state(can::BusState state);

  // For this step's Inputs, then cleared by end_step().
  std::uint32_t foreign_frames() const { return foreign_frames_; }
  std::uint32_t foreign_id() const { return foreign_id_; }
  safety::BusHealth bus_health() const { return worst_; }
  // After the step: counts restart; the health restarts from the current state.
  void end_step(can::BusState current);

  bool is_own_id(const dbc::CanFrame& frame) const;

 private:
  std::vector<safety::TxMessage> own_tx_;
  ClockPair now_{};
  std::int64_t floor_mono_ns_ = 0;
  std::int64_t previous_drain_mono_ns_ = 0;
  std::uint32_t foreign_frames_ = 0;
  std::uint32_t foreign_id_ = 0;
  safety::BusHealth worst_ = safety::BusHealth::kOk;
};

}  // namespace zeus::daemon
