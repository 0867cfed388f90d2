#include "rig.hpp"

#include <algorithm>
#include <cmath>

namespace zeus::safety::test {
namespace {

void put_i32(dbc::CanFrame& f, std::size_t at, std::int32_t v) {
  const auto u = static_cast<std::uint32_t>(v);
  for (std::size_t i = 0; i < 4; ++i) f.data[at + i] = static_cast<std::uint8_t>(u >> (8 * i));
}

void put_i16(dbc::CanFrame& f, std::size_t at, std::int16_t v) {
  const auto u = static_cast<std::uint16_t>(v);
  f.data[at] = static_cast<std::uint8_t>(u);
  f.data[at + 1] = static_cast<std::uint8_t>(u >> 8);
}

std::int16_t get_i16(const dbc::CanFrame& f, std::size_t at) {
  return static_cast<std::int16_t>(f.data[at] | (f.data[at + 1] << 8));
}

std::int32_t get_i32(const dbc::CanFrame& f, std::size_t at) {
  std::uint32_t u = 0;
  for (std::size_t i = 0; i < 4; ++i) u |= static_cast<std::uint32_t>(f.data[at + i]) << (8 * i);
  return static_cast<std::int32_t>(u);
}

dbc::CanFrame frame(std::uint32_t id) {
  dbc::CanFrame f;
  f.id = id;
  f.len = 8;
  return f;
}

}  // namespace

void TestEncoder::encode(const Actuation& a, const TxTick& tick, FrameSink& sink) const {
  dbc::CanFrame steer = frame(kSteerCmdId);
  steer.data[0] = a.enable ? 1 : 0;
  steer.data[1] = static_cast<std::uint8_t>(tick.cycle % 16);
  put_i16(steer, 2, static_cast<std::int16_t>(std::lround(a.enable ? a.steer_torque : 0.0)));
  put_i32(steer, 4, static_cast<std::int32_t>(std::lround(a.steer_angle_rad * 1e6)));
  sink.send(steer);

  dbc::CanFrame lon = frame(kLongCmdId);
  lon.data[0] = static_cast<std::uint8_t>((a.enable ? 1 : 0) | (static_cast<int>(a.gear) << 1));
  put_i32(lon, 1, static_cast<std::int32_t>(std::lround(a.accel_mps2 * 1e3)));
  Limits split;
  split.propulsion_min_mps2 = propulsion_min_mps2;
  lon.data[5] = static_cast<std::uint8_t>(std::lround(friction_brake_mps2(split, a) * 50.0));
  sink.send(lon);

  if (bad_only_when_enabled && !a.enable) return;
  if (extra_frame_id != 0) sink.send(frame(extra_frame_id));
  for (int i = 0; i < extra_frames; ++i) sink.send(frame(kSteerCmdId));
}

std::optional<DecodedCommand> TestDecoder::decode(const dbc::CanFrame& f) const {
  DecodedCommand d;
  const auto add = [&](TxQuantity q, double value, double resolution) {
    d.values.push_back({q, value, resolution * 0.5 * (1.0 + 1e-9)});
  };
  if (f.id == kSteerCmdId) {
    add(TxQuantity::kEnable, f.data[0], 0.0);
    add(TxQuantity::kSteerTorque, get_i16(f, 2), 1.0);
    add(TxQuantity::kSteerAngle, get_i32(f, 4) * 1e-6, 1e-6);
  } else if (f.id == kLongCmdId) {
    add(TxQuantity::kEnable, f.data[0] & 1, 0.0);
    add(TxQuantity::kGear, f.data[0] >> 1, 0.0);
    add(TxQuantity::kAccel, get_i32(f, 1) * 1e-3, 1e-3);
    add(TxQuantity::kBrakeDecel, f.data[5] / 50.0, 1.0 / 50.0);
  } else {
    return std::nullopt;
  }
  return d;
}

const TestDecoder& test_decoder() {
  static const TestDecoder decoder;
  return decoder;
}

std::optional<DecodedFrames> decode(const Outputs& out) {
  DecodedFrames d;
  bool steer = false;
  bool lon = false;
  for (const dbc::CanFrame& f : out.frames) {
    if (f.id == kSteerCmdId) {
      steer = true;
      d.steer_enable = f.data[0] == 1;
      d.cycle = f.data[1];
      d.steer_torque = get_i16(f, 2);
      d.steer_angle_rad = get_i32(f, 4) * 1e-6;
    } else if (f.id == kLongCmdId) {
      lon = true;
      d.long_enable = (f.data[0] & 1) != 0;
      d.gear = static_cast<Gear>(f.data[0] >> 1);
      d.accel_mps2 = get_i32(f, 1) * 1e-3;
      d.brake_decel_mps2 = f.data[5] / 50.0;
    }
  }
  if (!steer || !lon) return std::nullopt;
  return d;
}

Config make_config(const CommandEncoder* encoder) {
  Config c;
  c.rx = {{"steering_report", 10 * kMillisecond, 16, true},
          {"speed_report", 10 * kMillisecond, 16, true},
          {"status", 20 * kMillisecond, 0, false}};
  c.tx_whitelist = {{kSteerCmdId, false, 8}, {kLongCmdId, false, 8}};
  c.encoder = encoder;
  if (encoder != nullptr) c.decoder = &test_decoder();
  return c;
}

zeus::hal::DriverHealth health_of(const std::string& name, zeus::hal::HealthStatus status) {
  zeus::hal::DriverHealth h;
  h.name = name;
  h.status = status;
  return h;
}

Rig::Rig() : config(make_config(&encoder)), counters_(kMaxRxMessages, 0) {
  report.gear = Gear::kDrive;
}

const Outputs& Rig::tick(std::optional<Command> command, std::vector<Request> requests, TimeNs dt) {
  now_ns += dt;
  std::vector<RxEvent> events;
  if (!feedback_silent) {
    for (std::uint32_t i = 0; i < std::min(config.rx.size(), fed_messages); ++i) {
      events.push_back({i, now_ns, counters_[i], true});
      counters_[i] = (counters_[i] + 1) % 16;
    }
  }
  events.insert(events.end(), extra_events.begin(), extra_events.end());
  extra_events.clear();
  if (ecu_follows_enable) report.dbw_enabled = state.last_sent.enable;
  if (wheel_speeds_follow) {
    report.has_wheel_speeds = true;
    report.wheel_speed_mps.fill(report.speed_mps);
  }
  Inputs in = inputs;
  in.lease = lease;
  in.command = command;
  in.requests = requests;
  if (send_report && !feedback_silent) {
    report.stamp_ns = now_ns;
    in.report = report;
  }
  in.rx_events = events;
  in.health = health;
  in.deadline_overruns = overruns;
  StepResult r = step(config, state, in, now_ns);
  state = r.state;
  out = r.outputs;
  return out;
}

Command Rig::command(double steer_rad, double accel_mps2, double brake_mps2, Gear gear,
                     TimeNs dt) const {
  Command c;
  c.stamp_ns = now_ns + dt;
  c.steer_angle_rad = steer_rad;
  c.accel_mps2 = accel_mps2;
  c.brake_decel_mps2 = brake_mps2;
  c.gear = gear;
  c.lease = lease;
  return c;
}

void Rig::to_armed() {
  tick();
  tick(std::nullopt, {Request::kArm});
}

void Rig::to_engaged() {
  to_armed();
  tick(current(), {Request::kEngage});
}

void Rig::to_safe_stop() {
  to_engaged();
  tick(current(), {Request::kDisengage});
}

void Rig::to_fault() {
  tick();
  extra_events.push_back({0, now_ns + kPeriod, 0, false});
  tick();
}

}  // namespace zeus::safety::test
