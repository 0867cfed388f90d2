// What the core decides to actuate, and the seam through which the profile turns it into frames.
#pragma once

#include <cstdint>

#include "zeus/dbc/can_frame.hpp"
#include "zeus/safety/types.hpp"

namespace zeus::safety {

// Setpoints after every limit. enable == false means the ECU must not actuate anything:
// the other fields then only mirror the measured state, so frames stay plausible.
struct Actuation {
  bool enable = false;
  double steer_angle_rad = 0.0;
  double accel_mps2 = 0.0;
  double brake_decel_mps2 = 0.0;
  bool brake_hold = false;  // at standstill with brake_decel >= Limits::brake_hold_decel_mps2
  Gear gear = Gear::kNone;  // gear to request; kNone = no request
  // Torque-steered profiles (Limits::steer_torque): the EPS torque in raw actuator units, from
  // the steering angle above through panda's torque rules; 0 when disabled or not configured.
  double steer_torque = 0.0;
};

// Where an encoder puts frames. Implemented inside step() (whitelist check, bounded list).
class FrameSink {
 public:
  virtual void send(const dbc::CanFrame& frame) = 0;

 protected:
  ~FrameSink() = default;
};

// Per-step facts an encoder may use: `cycle` counts steps from 0 so a stateless encoder can
// derive rolling counters and decide which message is due (cycle % (period / step period)).
struct TxTick {
  TimeNs now_ns = 0;
  std::uint64_t cycle = 0;
};

// Implemented by daemon/vehicle for each profile: pure, deterministic, no I/O. Called once per
// step, in every mode (with enable == false outside ENGAGED/SAFE_STOP).
class CommandEncoder {
 public:
  virtual void encode(const Actuation& actuation, const TxTick& tick, FrameSink& sink) const = 0;

 protected:
  ~CommandEncoder() = default;
};

// A message the daemon may transmit. Anything else an encoder produces is dropped and FAULTs.
struct TxMessage {
  std::uint32_t id = 0;
  bool extended = false;
  std::uint8_t len = 8;  // exact payload length
  // Two frames of this id never closer than this (the profile's allowed transmit rate): a
  // frame sooner after the previous one is dropped and FAULTs. 0 = unchecked.
  TimeNs min_interval_ns = 0;
};

}  // namespace zeus::safety
