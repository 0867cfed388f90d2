#include "zeus/daemon/bus_intake.hpp"

#include <algorithm>
#include <limits>

namespace zeus::daemon {

std::int64_t receive_stamp_mono(std::int64_t stamp_real_ns, ClockPair now,
                                std::int64_t floor_mono_ns) {
  if (stamp_real_ns <= 0) return now.mono_ns;
  const std::int64_t age_ns = now.real_ns - stamp_real_ns;  // no overflow: both ~1.8e18 max
  const std::int64_t mono = now.mono_ns - age_ns;
  return std::clamp(mono, std::min(floor_mono_ns, now.mono_ns), now.mono_ns);
}

safety::BusHealth to_bus_health(can::BusState state) {
  switch (state) {
    case can::BusState::kErrorActive:
      return safety::BusHealth::kOk;
    case can::BusState::kErrorWarning:
      return safety::BusHealth::kWarning;
    case can::BusState::kErrorPassive:
      return safety::BusHealth::kPassive;
    case can::BusState::kBusOff:
      return safety::BusHealth::kBusOff;
  }
  return safety::BusHealth::kBusOff;  // an unknown state is not a healthy one
}

safety::BusHealth worse(safety::BusHealth a, safety::BusHealth b) {
  return static_cast<std::uint8_t>(a) >= static_cast<std::uint8_t>(b) ? a : b;
}

BusIntake::BusIntake(std::span<const safety::TxMessage> own_tx)
    : own_tx_(own_tx.begin(), own_tx.end()) {}

void BusIntake::begin_drain(ClockPair now) {
  floor_mono_ns_ = previous_drain_mono_ns_;
  previous_drain_mono_ns_ = now.mono_ns;
  now_ = now;
}

bool BusIntake::is_own_id(const dbc::CanFrame& frame) const {
  if (frame.error) return false;
  return std::any_of(own_tx_.begin(), own_tx_.end(), [&](const safety::TxMessage& m) {
    return m.id == frame.id && m.extended == frame.extended;
  });
}

std::int64_t BusIntake::on_frame(const dbc::CanFrame& frame) {
  if (is_own_id(frame)) {
    if (foreign_frames_ == 0) foreign_id_ = frame.id;
    if (foreign_frames_ < std::numeric_limits<std::uint32_t>::max()) ++foreign_frames_;
  }
  return receive_stamp_mono(frame.stamp_ns, now_, floor_mono_ns_);
}

void BusIntake::on_bus_state(can::BusState state) {
  worst_ = worse(worst_, to_bus_health(state));
}

void BusIntake::end_step(can::BusState current) {
  foreign_frames_ = 0;
  foreign_id_ = 0;
  worst_ = to_bus_health(current);
}

}  // namespace zeus::daemon
