// A fake car around the pure core: a fake clock, feedback frames with correct counters on
// every step, a real CommandEncoder that packs the actuation into frames, and helpers to
// bring the core into each mode the way the daemon would.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "zeus/safety/core.hpp"

namespace zeus::safety::test {

constexpr TimeNs kPeriod = 10 * kMillisecond;
constexpr std::uint32_t kSteerCmdId = 0x61;
constexpr std::uint32_t kLongCmdId = 0x62;

// Packs an Actuation into two 8-byte frames: steering (enable, torque in units, angle in urad)
// and longitudinal (accel in mm/s^2, brake in 1/50 m/s^2, gear). Optional misbehaviour for TX
// tests.
class TestEncoder final : public CommandEncoder {
 public:
  void encode(const Actuation& a, const TxTick& tick, FrameSink& sink) const override;

  std::uint32_t extra_frame_id = 0;    // nonzero: also emit this id (off the whitelist)
  int extra_frames = 0;                // emit this many more whitelisted frames
  bool bad_only_when_enabled = false;  // misbehave only while enable is set
  // Its brake byte is the friction brake's share (friction_brake_mps2 with this floor), as a
  // profile's encoder splits: keep equal to Config::limits.propulsion_min_mps2.
  double propulsion_min_mps2 = Limits{}.propulsion_min_mps2;
};

// The TestEncoder's frames read back for the core's TX decode check (make_config sets it).
class TestDecoder final : public CommandDecoder {
 public:
  std::optional<DecodedCommand> decode(const dbc::CanFrame& frame) const override;
};
const TestDecoder& test_decoder();

// What a frame pair says, decoded back (the property test checks frames, not just setpoints).
struct DecodedFrames {
  bool steer_enable = false;
  double steer_angle_rad = 0.0;
  double steer_torque = 0.0;
  bool long_enable = false;
  double accel_mps2 = 0.0;
  double brake_decel_mps2 = 0.0;
  Gear gear = Gear::kNone;
  std::uint64_t cycle = 0;
};
std::optional<DecodedFrames> decode(const Outputs& out);

// The rig's messages; with an encoder also test_decoder() as Config::decoder.
Config make_config(const CommandEncoder* encoder);

zeus::hal::DriverHealth health_of(const std::string& name, zeus::hal::HealthStatus status);

class Rig {
 public:
  Rig();

  // One control period: advances the clock by dt, delivers one good frame of every feedback
  // message (unless feedback_silent) and the current report, then steps.
  const Outputs& tick(std::optional<Command> command = std::nullopt,
                      std::vector<Request> requests = {}, TimeNs dt = kPeriod);
  // A command stamped at the next tick's time.
  Command command(double steer_rad, double accel_mps2, double brake_mps2 = 0.0,
                  Gear gear = Gear::kNone, TimeNs dt = kPeriod) const;
  Command current() const { return command(hold_steer, hold_accel); }

  // Drive the core into a mode through its public inputs only.
  void to_armed();
  void to_engaged();
  void to_safe_stop();  // via disengage
  void to_fault();      // via a bad checksum

  Mode mode() const { return state.mode; }
  const RequestReply& reply(std::size_t i = 0) const { return out.replies[i]; }

  TestEncoder encoder;
  Config config;
  State state;
  Outputs out;
  TimeNs now_ns = 1 * kSecond;
  VehicleReport report;
  std::vector<RxEvent> extra_events;  // appended to the next tick's feedback, then cleared
  std::vector<zeus::hal::DriverHealth> health;
  bool feedback_silent = false;
  std::size_t fed_messages = kMaxRxMessages;  // only the first this many are fed automatically
  bool send_report = true;
  std::uint32_t overruns = 0;
  double hold_steer = 0.0;
  double hold_accel = 0.0;
  std::uint64_t lease = 0;  // Inputs::lease, and the lease command() stamps
  // The ECU reports dbw_enabled = the enable we sent in the previous step (it follows).
  bool ecu_follows_enable = true;
  // Wheel speeds reported (has_wheel_speeds) and set to the vehicle speed at every tick.
  bool wheel_speeds_follow = false;
  Inputs inputs;  // the fields tick() does not set (bus health, foreign frames, GNSS speed)

 private:
  std::vector<std::uint32_t> counters_;
};

}  // namespace zeus::safety::test
