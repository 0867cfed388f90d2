#include "zeus/envelope/checker.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <span>

#include "rate_window.hpp"
#include "report_history.hpp"
#include "zeus/envelope/crc.hpp"
#include "zeus/envelope/error.hpp"

namespace zeus::envelope {
namespace {

using detail::kUnlimited;
using detail::RateWindow;
using detail::SpeedHistory;
using detail::SpeedWindow;

// Checksum schemes: zeus_dbw's CRC, a plain XOR, and openpilot's three GM formulas
// (opendbc/car/gm/gmcan.py), written from their published definitions.
enum class Scheme : std::uint8_t {
  kNone,
  kCrc8J1850,
  kXor8,
  kGmLkas,
  kGmGasRegen,
  kGmFrictionBrake
};

struct Field {
  const FieldSpec* spec = nullptr;
  const SignalDef* signal = nullptr;
  explicit operator bool() const { return spec != nullptr; }
};

struct Command {
  const MessageSpec* spec = nullptr;
  const MessageDef* message = nullptr;
  const SignalDef* counter = nullptr;
  const SignalDef* checksum = nullptr;
  Scheme scheme = Scheme::kNone;
  std::uint64_t checksum_bytes = 0;  // payload bytes holding the checksum (not covered)
  Field steer, steer_active, accel, long_active, brake, brake_active, brake_hold, gear, enable,
      steer_rate_limit, steer_torque, brake_state;
  bool accel_is_propulsion = false;
  std::vector<Field> constants;
  std::int64_t cycle_ns = 0;         // 0: unknown
  std::int64_t min_interval_ns = 0;  // 0: not checked
  double step_cap_s = kUnlimited;    // core time between two frames: steps per frame × period
};

struct Report {
  const MessageSpec* spec = nullptr;
  const MessageDef* message = nullptr;
  Field speed, gear, driver_torque;
};

struct Value {
  double q = 0.0;    // the quantity
  double lsb = 0.0;  // one raw step of the signal, in the quantity's unit
};

std::span<const std::uint8_t> payload(const RecordedFrame& f) {
  return {f.data.data(), f.length};
}

std::optional<std::uint64_t> raw_of(const RecordedFrame& f, const SignalDef& s) {
  std::uint64_t raw = 0;
  if (!extract_bits(payload(f), s.bits, raw)) return std::nullopt;
  return raw;
}

std::optional<Value> read(const RecordedFrame& f, const Field& field) {
  const auto raw = raw_of(f, *field.signal);
  if (!raw) return std::nullopt;
  const SignalDef& s = *field.signal;
  const double signal_value =
      field.spec->raw ? static_cast<double>(to_signed(s.bits, *raw)) : s.physical(*raw);
  const double step = field.spec->raw ? 1.0 : std::fabs(s.factor);
  Value v;
  v.q = field.spec->to_quantity(signal_value);
  const double next = field.spec->to_quantity(signal_value + step);
  const double previous = field.spec->to_quantity(signal_value - step);
  const double lsb = std::max(std::fabs(next - v.q), std::fabs(v.q - previous));
  v.lsb = std::isfinite(lsb) ? lsb : 0.0;
  return v;
}

bool on(const std::optional<Value>& v) {
  return v && v->q >= 0.5;
}

std::uint64_t raw_or_zero(const RecordedFrame& f, const SignalDef* s) {
  if (s == nullptr) return 0;
  return raw_of(f, *s).value_or(0);
}

// What the checksum field must hold for this frame's other contents.
std::uint64_t compute_checksum(const Command& c, const RecordedFrame& f) {
  const std::uint64_t counter = raw_or_zero(f, c.counter);
  switch (c.scheme) {
    case Scheme::kGmLkas: {
      // 0x1000 - (lkas_active << 11) - (apply_steer & 0x7ff) - idx
      const std::uint64_t active = raw_or_zero(f, c.steer_active.signal);
      const std::uint64_t torque = raw_or_zero(f, c.steer_torque.signal) & 0x7FF;
      return (0x1000 - (active << 11) - torque - counter) & 0xFFF;
    }
    case Scheme::kGmGasRegen:
      // ((0xff - dat[1]) << 16) | ((0xff - dat[2]) << 8) | ((0x100 - dat[3] - idx) & 0xff)
      return ((0xFFU - f.data[1]) & 0xFFU) << 16 | ((0xFFU - f.data[2]) & 0xFFU) << 8 |
             ((0x100U - f.data[3] - counter) & 0xFFU);
    case Scheme::kGmFrictionBrake: {
      // 0x10000 - (mode << 12) - brake - idx, brake = the 12 bits of -apply_brake
      const std::uint64_t mode = raw_or_zero(f, c.brake_state.signal);
      const std::uint64_t brake = raw_or_zero(f, c.brake.signal) & 0xFFF;
      return (0x10000 - (mode << 12) - brake - counter) & 0xFFFF;
    }
    case Scheme::kNone:
    case Scheme::kCrc8J1850:
    case Scheme::kXor8:
      break;
  }
  std::uint8_t xor_sum = 0;
  std::uint8_t covered[64];
  std::size_t n = 0;
  for (std::size_t i = 0; i < f.length; ++i) {
    if ((c.checksum_bytes >> i) & 1U) continue;
    covered[n++] = f.data[i];
    xor_sum ^= f.data[i];
  }
  if (c.scheme == Scheme::kXor8) return xor_sum;
  return crc8_sae_j1850({covered, n});
}

std::string describe_speed(const SpeedWindow& w) {
  if (!w.known) return "speed unknown (no speed report yet)";
  return fmt::format("speed {:.2f} m/s (lowest reported around the frame)", w.lowest);
}

}  // namespace

struct EnvelopeChecker::Impl {
  EnvelopeProfile profile;
  DbcText dbc;
  CheckOptions options;
  std::vector<Command> commands;
  std::vector<Report> reports;

  const Command* command_for(const RecordedFrame& f) const {
    for (const auto& c : commands) {
      if (c.message->id == f.id && c.message->extended == f.extended) return &c;
    }
    return nullptr;
  }
  const Report* report_for(const RecordedFrame& f) const {
    for (const auto& r : reports) {
      if (r.message->id == f.id && r.message->extended == f.extended) return &r;
    }
    return nullptr;
  }
  const MessageDef* message_of(const RecordedFrame& f) const {
    if (f.error || f.remote) return nullptr;
    if (const auto* c = command_for(f)) return c->message;
    if (const auto* r = report_for(f)) return r->message;
    return nullptr;
  }

  [[noreturn]] void fail(int line, const std::string& what) const {
    throw InputError(fmt::format("{}:{}: {}", profile.yaml_path.string(), line, what));
  }

  const MessageDef& message_named(const MessageSpec& spec) const {
    const MessageDef* m = dbc.find(spec.name);
    if (m == nullptr)
      fail(spec.line, fmt::format("message {} is not in {}", spec.name, dbc.source));
    return *m;
  }

  const SignalDef& signal_named(const MessageSpec& spec, const MessageDef& m,
                                const std::string& name, int line) const {
    const SignalDef* s = m.signal(name);
    if (s == nullptr) {
      fail(line, fmt::format("{}: signal {} is not in message {} of {}", spec.name, name, m.name,
                             dbc.source));
    }
    return *s;
  }

  void resolve_command(const MessageSpec& spec) {
    Command c;
    c.spec = &spec;
    c.message = &message_named(spec);
    const MessageDef& m = *c.message;
    if (!spec.counter.empty()) c.counter = &signal_named(spec, m, spec.counter, spec.line);
    if (!spec.checksum_signal.empty()) {
      c.checksum = &signal_named(spec, m, spec.checksum_signal, spec.line);
      const std::pair<const char*, Scheme> schemes[] = {
          {"crc8_j1850", Scheme::kCrc8J1850},
          {"xor8", Scheme::kXor8},
          {"gm_lkas_steer_12bit", Scheme::kGmLkas},
          {"gm_gas_regen", Scheme::kGmGasRegen},
          {"gm_friction_brake", Scheme::kGmFrictionBrake},
      };
      for (const auto& [name, scheme] : schemes) {
        if (spec.checksum_scheme == name) c.scheme = scheme;
      }
      if (c.scheme == Scheme::kNone) {
        fail(spec.line, fmt::format("{}: checksum scheme '{}' is not implemented by the checker "
                                    "(crc8_j1850, xor8, gm_lkas_steer_12bit, gm_gas_regen, "
                                    "gm_friction_brake)",
                                    spec.name, spec.checksum_scheme));
      }
      const bool byte_scheme = c.scheme == Scheme::kCrc8J1850 || c.scheme == Scheme::kXor8;
      if (byte_scheme && (c.checksum->bits.length != 8 ||
                          c.checksum->bits.start % 8 != (c.checksum->bits.intel ? 0 : 7))) {
        fail(spec.line, fmt::format("{}: checksum {} must be one whole byte for {}", spec.name,
                                    spec.checksum_signal, spec.checksum_scheme));
      }
      c.checksum_bytes = bytes_touched(c.checksum->bits);
    }
    for (const auto& field : spec.fields) {
      const Field f{&field, &signal_named(spec, m, field.signal, field.line)};
      const std::string& q = field.quantity;
      if (field.constant) {
        c.constants.push_back(f);
      } else if (q == "steer_angle_rad") {
        c.steer = f;
      } else if (q == "steer_active") {
        c.steer_active = f;
      } else if (q == "propulsion_mps2" || q == "accel_mps2") {
        c.accel = f;
        c.accel_is_propulsion = q == "propulsion_mps2";
      } else if (q == "long_active") {
        c.long_active = f;
      } else if (q == "brake_decel_mps2") {
        c.brake = f;
      } else if (q == "brake_active") {
        c.brake_active = f;
      } else if (q == "brake_hold" || q == "standstill_hold") {
        c.brake_hold = f;
      } else if (q == "gear") {
        c.gear = f;
      } else if (q == "enable") {
        c.enable = f;
      } else if (q == "steer_rate_limit_radps") {
        c.steer_rate_limit = f;
      } else if (q == "steer_torque") {
        c.steer_torque = f;
      } else if (q == "brake_state") {
        c.brake_state = f;
      }
    }
    // The GM formulas are over named fields: the profile must map them.
    const auto needs = [&](const Field& f, const char* quantity) {
      if (!f) {
        fail(spec.line, fmt::format("{}: checksum scheme {} needs the field mapped to {}",
                                    spec.name, spec.checksum_scheme, quantity));
      }
    };
    if (c.scheme == Scheme::kGmLkas) {
      needs(c.steer_active, "steer_active");
      needs(c.steer_torque, "steer_torque");
    }
    if (c.scheme == Scheme::kGmFrictionBrake) {
      needs(c.brake_state, "brake_state");
      needs(c.brake, "brake_decel_mps2");
    }
    const std::optional<double> cycle_ms = spec.cycle_ms ? spec.cycle_ms : m.cycle_ms;
    if (cycle_ms && *cycle_ms > 0.0) c.cycle_ns = static_cast<std::int64_t>(*cycle_ms * 1e6);
    const double period_ns = options.control_period_ms * 1e6;
    if (c.cycle_ns > 0 && period_ns > 0) {
      const double steps = std::max(1.0, std::round(static_cast<double>(c.cycle_ns) / period_ns));
      c.step_cap_s = steps * period_ns * 1e-9;
    }
    if (spec.min_interval_ms) {
      c.min_interval_ns = static_cast<std::int64_t>(*spec.min_interval_ms * 1e6);
    } else {
      c.min_interval_ns = c.cycle_ns / 2;  // zeusd never steps faster than half a period
    }
    commands.push_back(c);
  }

  void resolve_report(const MessageSpec& spec) {
    Report r;
    r.spec = &spec;
    r.message = &message_named(spec);
    for (const auto& field : spec.fields) {
      if (field.quantity == "speed_mps") {
        r.speed = {&field, &signal_named(spec, *r.message, field.signal, field.line)};
      } else if (field.quantity == "gear") {
        r.gear = {&field, &signal_named(spec, *r.message, field.signal, field.line)};
      } else if (field.quantity == "driver_torque_nm") {
        r.driver_torque = {&field, &signal_named(spec, *r.message, field.signal, field.line)};
      }
    }
    reports.push_back(r);
  }

  void seal(RecordedFrame& f) const {
    const Command* c = command_for(f);
    if (c == nullptr || c->checksum == nullptr) return;
    insert_bits({f.data.data(), f.length}, c->checksum->bits, compute_checksum(*c, f));
  }
};

namespace {

using Impl = EnvelopeChecker::Impl;

struct CommandState {
  std::optional<std::size_t> last_index;
  std::int64_t last_stamp_ns = 0;
  std::optional<std::uint64_t> last_counter;
  RateWindow steer_rate, lat_jerk, jerk_up, jerk_down, brake_rate;
  bool steer_was_active = false;
  double last_steer = 0.0;
  bool accel_was_active = false;
  double last_accel = 0.0;
  std::optional<double> last_gear_request;
  double last_torque = 0.0;  // 0 after a released frame, as the hook's

  CommandState(std::int64_t window_ns, std::int64_t slack_ns)
      : steer_rate(window_ns, slack_ns),
        lat_jerk(window_ns, slack_ns),
        jerk_up(window_ns, slack_ns),
        jerk_down(window_ns, slack_ns),
        brake_rate(window_ns, slack_ns) {}
};

// A frame with an actuator active while the newest enable frame said off: fine if the next
// enable frame (within a cycle) says on, as when zeusd engages in a step without an enable
// frame; a violation otherwise.
struct PendingEnable {
  std::size_t index;
  std::int64_t stamp_ns;
  std::string fields;
};

class Run {
 public:
  Run(const Impl& impl, const Recording& recording)
      : impl_(impl),
        limits_(impl.profile.limits),
        recording_(recording),
        jitter_ns_(static_cast<std::int64_t>(impl.options.interval_jitter_ms * 1e6)),
        slack_s_((impl.options.stamp_slack_ms < 0 ? impl.options.control_period_ms
                                                  : impl.options.stamp_slack_ms) *
                 1e-3) {
    const auto window_ns = static_cast<std::int64_t>(impl.options.window_ms * 1e6);
    const auto slack_ns = static_cast<std::int64_t>(slack_s_ * 1e9);
    for (std::size_t i = 0; i < impl.commands.size(); ++i) {
      states_.emplace_back(window_ns, slack_ns);
    }
    for (const auto& c : impl.commands) {
      if (c.enable) enable_cycle_ns_ = std::max(enable_cycle_ns_, c.cycle_ns);
      if (c.brake) has_brake_ = true;
    }
  }

  CheckSummary run() {
    const auto& frames = recording_.frames;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const RecordedFrame& f = frames[i];
      ++summary_.frames;
      if (f.error) continue;
      if (const Command* c = impl_.command_for(f)) {
        if (f.direction == Direction::kReceived) {
          ++summary_.foreign_frames;
          if (impl_.options.foreign_is_violation) {
            add(f, "foreign_sender", 0, 0,
                fmt::format("{} received by the recorder: another node sends zeusd's command id",
                            c->message->name));
          }
          continue;
        }
        ++summary_.command_frames;
        command(i, f, *c);
      } else if (const Report* r = impl_.report_for(f)) {
        ++summary_.report_frames;
        if (f.direction == Direction::kTransmitted) not_whitelisted(f);
        report(i, f, *r);
      } else if (f.direction == Direction::kTransmitted) {
        not_whitelisted(f);
      }
    }
    for (const auto& p : pending_enable_) {
      const auto& f = frames[p.index];
      if (frames.back().stamp_ns - p.stamp_ns > enable_cycle_ns_ * 3 / 2 + jitter_ns_) {
        enable_violation(f, p.fields, "no enable frame followed");
      }
    }
    return std::move(summary_);
  }

 private:
  void add(const RecordedFrame& f, std::string rule, double value, double bound,
           std::string detail) {
    summary_.violations.push_back({recording_.source, f.line, format_frame(f), std::move(rule),
                                   value, bound, std::move(detail)});
  }

  void not_whitelisted(const RecordedFrame& f) {
    add(f, "tx_whitelist", static_cast<double>(f.id), 0,
        "zeusd transmitted a frame that is not one of the profile's command messages");
  }

  void enable_violation(const RecordedFrame& f, const std::string& fields, const char* why) {
    add(f, "enable", 1, 0,
        fmt::format("{} on while the newest enable request is off ({})", fields, why));
  }

  void report(std::size_t index, const RecordedFrame& f, const Report& r) {
    if (f.length != r.message->length) return;  // not decodable; zeusd faults on it
    if (r.speed) {
      if (const auto v = read(f, r.speed)) speeds_.push(index, v->q, v->lsb);
    }
    if (r.gear) {
      if (const auto g = read(f, r.gear); g && std::isfinite(g->q)) reported_gear_ = g->q;
    }
    if (r.driver_torque) {
      if (const auto v = read(f, r.driver_torque)) driver_torques_.push(index, v->q, v->lsb);
    }
  }

  void command(std::size_t index, const RecordedFrame& f, const Command& c) {
    CommandState& st = states_[static_cast<std::size_t>(&c - impl_.commands.data())];
    const MessageDef& m = *c.message;
    if (f.fd || f.remote || f.length != m.length) {
      add(f, "frame_format", f.length, m.length,
          fmt::format("{} must be a classic data frame of {} bytes", m.name, m.length));
      return;
    }
    integrity(f, c, st);
    timing(f, c, st);
    ranges(f, c);
    const SpeedWindow speed = speeds_.window(st.last_index, index);
    if (c.enable) enable_frame(f, c);
    active_without_enable(index, f, c);
    if (c.steer) steering(f, c, st, speed);
    if (c.steer_torque) torque(f, c, st, driver_torques_.window(st.last_index, index));
    if (c.accel) longitudinal(f, c, st, speed);
    if (c.brake) braking(f, c, st);
    if (c.brake_hold) holding(f, c, speed);
    if (c.gear) gear(f, c, st, speed);
    st.last_index = index;
    st.last_stamp_ns = f.stamp_ns;
  }

  void integrity(const RecordedFrame& f, const Command& c, CommandState& st) {
    if (c.checksum != nullptr) {
      const auto got = raw_of(f, *c.checksum);
      const std::uint64_t want = compute_checksum(c, f);
      if (got && *got != want) {
        add(f, "checksum", static_cast<double>(*got), static_cast<double>(want),
            fmt::format("{} {} 0x{:02X}, {} over the other bytes gives 0x{:02X}", c.message->name,
                        c.spec->checksum_signal, *got, c.spec->checksum_scheme, want));
      }
    }
    if (c.counter != nullptr) {
      if (const auto got = raw_of(f, *c.counter)) {
        const std::uint64_t modulus =
            c.counter->bits.length >= 64 ? 0 : (std::uint64_t{1} << c.counter->bits.length);
        if (st.last_counter) {
          const std::uint64_t want =
              modulus == 0 ? *st.last_counter + 1 : (*st.last_counter + 1) % modulus;
          if (*got != want) {
            add(f, "counter", static_cast<double>(*got), static_cast<double>(want),
                fmt::format("{} {} must follow {} by one", c.message->name, c.spec->counter,
                            *st.last_counter));
          }
        }
        st.last_counter = *got;
      }
    }
  }

  void timing(const RecordedFrame& f, const Command& c, const CommandState& st) {
    if (!st.last_index || c.min_interval_ns <= 0) return;
    const std::int64_t interval = f.stamp_ns - st.last_stamp_ns;
    if (interval < c.min_interval_ns - jitter_ns_) {
      add(f, "min_interval", static_cast<double>(interval) / 1e6,
          static_cast<double>(c.min_interval_ns) / 1e6,
          fmt::format("{} frames {:.3f} ms apart, never closer than {:.3f} ms (less {:.1f} ms "
                      "interval jitter)",
                      c.message->name, static_cast<double>(interval) / 1e6,
                      static_cast<double>(c.min_interval_ns) / 1e6,
                      static_cast<double>(jitter_ns_) / 1e6));
    }
  }

  void ranges(const RecordedFrame& f, const Command& c) {
    for (const auto& s : c.message->signals) {
      if (!s.has_range()) continue;
      const auto raw = raw_of(f, s);
      if (!raw) continue;
      const double v = s.physical(*raw);
      const double half_lsb = std::fabs(s.factor) / 2;
      if (v < s.minimum - half_lsb || v > s.maximum + half_lsb) {
        add(f, "dbc_range", v, v < s.minimum ? s.minimum : s.maximum,
            fmt::format("{}.{} = {} outside the DBC range [{}|{}]", c.message->name, s.name, v,
                        s.minimum, s.maximum));
      }
    }
    for (const auto& field : c.constants) {
      const auto v = read(f, field);
      if (v && std::fabs(v->q - *field.spec->constant) > v->lsb / 2 + 1e-9) {
        add(f, "constant", v->q, *field.spec->constant,
            fmt::format("{}.{} must carry the profile's constant {}", c.message->name,
                        field.signal->name, *field.spec->constant));
      }
    }
    if (c.steer_rate_limit) {
      const auto v = read(f, c.steer_rate_limit);
      const double fastest = limits_.fastest_steer_rate();
      if (v && v->q > fastest + v->lsb) {
        add(f, "steer_rate_limit", v->q, fastest,
            fmt::format("{}.{} lets the ECU steer faster than the rate table allows",
                        c.message->name, c.steer_rate_limit.signal->name));
      }
    }
  }

  void enable_frame(const RecordedFrame& f, const Command& c) {
    const bool enabled = on(read(f, c.enable));
    latest_enable_ = enabled;
    for (const auto& p : pending_enable_) {
      const bool engaged_in_time =
          enabled && f.stamp_ns - p.stamp_ns <= enable_cycle_ns_ * 3 / 2 + jitter_ns_;
      if (!engaged_in_time)
        enable_violation(recording_.frames[p.index], p.fields, "the next enable frame was off");
    }
    pending_enable_.clear();
  }

  // Is the actuator of this frame active? Its own active bit if the profile maps one, else
  // the newest enable request, else (no enable message) always.
  bool active(const RecordedFrame& f, const Field& bit) const {
    if (bit) return on(read(f, bit));
    return latest_enable_.value_or(true);
  }

  void active_without_enable(std::size_t index, const RecordedFrame& f, const Command& c) {
    if (!latest_enable_.has_value() || *latest_enable_) return;
    std::string fields;
    for (const Field* bit : {&c.steer_active, &c.long_active, &c.brake_active, &c.brake_hold}) {
      if (*bit && on(read(f, *bit))) {
        fields += (fields.empty() ? "" : ", ") + bit->signal->name;
      }
    }
    if (!fields.empty())
      pending_enable_.push_back({index, f.stamp_ns, c.message->name + "." + fields});
  }

  // The highest rate the table allows between the lowest and highest speed of the window.
  double steer_rate_for(const SpeedWindow& w) const {
    if (!w.known) return limits_.fastest_steer_rate();
    double rate = std::max(limits_.steer_rate_at(w.lowest), limits_.steer_rate_at(w.highest));
    for (const auto& [speed, r] : limits_.steer_rate_table) {
      if (speed >= w.lowest && speed <= w.highest) rate = std::max(rate, r);
    }
    return rate;
  }

  double curvature(double steer_rad) const {
    return std::tan(steer_rad / limits_.steer_ratio) / limits_.wheelbase_m;
  }

  void steering(const RecordedFrame& f, const Command& c, CommandState& st,
                const SpeedWindow& speed) {
    const auto v = read(f, c.steer);
    if (!v) return;
    if (!active(f, c.steer_active)) {
      // Disabled frames mirror the measured angle; a run starts again from the car.
      st.steer_rate.reset();
      st.lat_jerk.reset();
      st.steer_was_active = false;
      return;
    }
    const double angle = v->q;
    const double lsb = v->lsb;
    const std::string name = c.message->name + "." + c.steer.signal->name;
    if (std::fabs(angle) > limits_.steer_angle_max_rad + lsb) {
      add(f, "steer_angle", std::fabs(angle), limits_.steer_angle_max_rad,
          fmt::format("|{}| beyond steer_angle_max_rad", name));
    }
    const double v2 = speed.lowest * speed.lowest;
    const double lateral = v2 * std::fabs(curvature(std::max(0.0, std::fabs(angle) - lsb)));
    const bool moving_in =
        st.steer_was_active && std::fabs(angle) <= std::fabs(st.last_steer) + lsb;
    if (lateral > limits_.lat_accel_max_mps2 + 1e-9 && !moving_in) {
      add(f, "lat_accel", lateral, limits_.lat_accel_max_mps2,
          fmt::format("v²·tan(|{}|/{})/{} at {}, and not moving back toward the bound", name,
                      limits_.steer_ratio, limits_.wheelbase_m, describe_speed(speed)));
    }
    const double rate = steer_rate_for(speed);
    if (const auto e =
            st.steer_rate.push(f.stamp_ns, angle, {rate, rate, c.step_cap_s}, lsb, true)) {
      add(f, "steer_rate", std::fabs(e->change), e->bound,
          fmt::format("{} moved {:+.5f} rad in {:.1f} ms; the rate table allows {:.3f} rad/s at "
                      "{} ({})",
                      name, e->change, e->span_s * 1e3, rate, describe_speed(speed), slack()));
    }
    if (speed.known && v2 > 1e-6) {
      const double k_rate = limits_.lat_jerk_max_mps3 / v2;
      const double k_lsb =
          std::fabs(curvature(std::fabs(angle) + lsb) - curvature(std::fabs(angle)));
      if (const auto e = st.lat_jerk.push(f.stamp_ns, curvature(angle),
                                          {k_rate, k_rate, c.step_cap_s}, k_lsb, true)) {
        add(f, "lat_jerk", std::fabs(e->change) * v2 / std::max(e->span_s, 1e-9),
            e->bound * v2 / std::max(e->span_s, 1e-9),
            fmt::format("{}: curvature moved {:+.6f} 1/m in {:.1f} ms at {}; lat_jerk_max_mps3 "
                        "{} allows {:.6f}",
                        name, e->change, e->span_s * 1e3, describe_speed(speed),
                        limits_.lat_jerk_max_mps3, e->bound));
      }
    } else {
      st.lat_jerk.push(f.stamp_ns, curvature(angle), {}, 0, false);
    }
    st.steer_was_active = true;
    st.last_steer = angle;
  }

  // Torque-steered profiles (panda's GM rules, the profile's hook limits, raw units): no torque
  // while released, |torque| <= max, per-frame change up/down limits, and the driver limit.
  void torque(const RecordedFrame& f, const Command& c, CommandState& st,
              const detail::ReportWindow& driver) {
    const auto v = read(f, c.steer_torque);
    if (!v) return;
    const double t = v->q;
    const std::string name = c.message->name + "." + c.steer_torque.signal->name;
    if (!active(f, c.steer_active)) {
      if (t != 0.0) add(f, "steer_torque", t, 0.0, name + " applies torque while released");
      st.last_torque = 0.0;
      return;
    }
    const double last = st.last_torque;
    st.last_torque = t;
    if (!impl_.profile.torque) return;
    const TorqueLimits& k = *impl_.profile.torque;
    if (std::fabs(t) > k.max_torque) {
      add(f, "steer_torque", std::fabs(t), k.max_torque, name + " beyond max_torque");
    }
    const double up = last + (last >= 0.0 ? k.max_rate_up : k.max_rate_down);
    const double down = last - (last > 0.0 ? k.max_rate_down : k.max_rate_up);
    if (t > up || t < down) {
      add(f, "steer_torque_rate", t - last, t > up ? up - last : down - last,
          fmt::format("{} moved from {} to {} in one frame (max_rate_up {}, max_rate_down {})",
                      name, last, t, k.max_rate_up, k.max_rate_down));
    }
    if (driver.known) {
      // The bounds grow with the driver's torque in their direction: take the most permissive
      // driver torque reported around the frame.
      const double hi = std::max(
          std::min(k.max_torque,
                   k.max_torque + (k.driver_allowance + driver.max * k.driver_torque_per_nm) *
                                      k.driver_factor),
          0.0);
      const double lo = std::min(
          std::max(-k.max_torque,
                   -k.max_torque + (-k.driver_allowance + driver.min * k.driver_torque_per_nm) *
                                       k.driver_factor),
          0.0);
      // Above the bound the core brings the torque down at max_rate_down (the rate rule above
      // checks how fast): only a torque that does not shrink toward the bound violates it.
      const bool above = t > hi + v->lsb && t >= last;
      const bool below = t < lo - v->lsb && t <= last;
      if (above || below) {
        add(f, "steer_torque_driver", t, t > hi ? hi : lo,
            fmt::format("{} against the driver's {:.2f}..{:.2f} Nm", name, driver.min, driver.max));
      }
    }
  }

  void longitudinal(const RecordedFrame& f, const Command& c, CommandState& st,
                    const SpeedWindow& speed) {
    const auto v = read(f, c.accel);
    if (!v) return;
    const double accel = v->q;
    const double lsb = v->lsb;
    if (!active(f, c.long_active)) {
      // Released: the next run starts from this (zero) setpoint, as the core's does.
      st.jerk_up.reset();
      st.jerk_down.reset();
      st.jerk_up.push(f.stamp_ns, accel, {}, 0, false);
      st.jerk_down.push(f.stamp_ns, std::min(accel, 0.0), {}, 0, false);
      st.accel_was_active = false;
      st.last_accel = accel;
      return;
    }
    const std::string name = c.message->name + "." + c.accel.signal->name;
    if (accel > limits_.accel_max_mps2 + lsb) {
      add(f, "accel_max", accel, limits_.accel_max_mps2, name + " above accel_max_mps2");
    }
    if (accel < limits_.accel_min_mps2 - lsb) {
      add(f, "accel_min", accel, limits_.accel_min_mps2, name + " below accel_min_mps2");
    }
    if (speed.known && speed.lowest >= limits_.speed_max_mps) {
      double cap = speed.lowest > limits_.speed_max_mps ? -limits_.overspeed_decel_mps2 : 0.0;
      if (c.accel_is_propulsion) cap = std::max(cap, impl_.profile.propulsion_min_mps2);
      const bool coming_down = st.accel_was_active && accel <= st.last_accel + lsb;
      if (accel > cap + lsb && !coming_down) {
        add(f, "speed_cap", accel, cap,
            fmt::format("{} at {} (speed_max_mps {}), and not coming down", name,
                        describe_speed(speed), limits_.speed_max_mps));
      }
    }
    // Rising: jerk_up (a safe stop may use safe_stop_jerk). Falling: removing propulsion is
    // free (a stop takes it away at once); below zero the deceleration grows at jerk_down.
    const double up = std::max(limits_.jerk_up_max_mps3, limits_.safe_stop_jerk_mps3);
    const double down = std::max(limits_.jerk_down_max_mps3, limits_.safe_stop_jerk_mps3);
    if (const auto e =
            st.jerk_up.push(f.stamp_ns, accel, {up, kUnlimited, c.step_cap_s}, lsb, true)) {
      add(f, "jerk", e->change / std::max(e->span_s, 1e-9), up,
          fmt::format("{} rose {:+.4f} m/s² in {:.1f} ms; allowed {:.4f} (jerk_up_max_mps3 {}, "
                      "{})",
                      name, e->change, e->span_s * 1e3, e->bound, up, slack()));
    }
    if (const auto e = st.jerk_down.push(f.stamp_ns, std::min(accel, 0.0),
                                         {kUnlimited, down, c.step_cap_s}, lsb, true)) {
      add(f, "jerk", e->change / std::max(e->span_s, 1e-9), -down,
          fmt::format("{} fell {:+.4f} m/s² below zero in {:.1f} ms; allowed {:.4f} "
                      "(jerk_down_max_mps3 {}, {})",
                      name, e->change, e->span_s * 1e3, e->bound, down, slack()));
    }
    st.accel_was_active = true;
    st.last_accel = accel;
  }

  void braking(const RecordedFrame& f, const Command& c, CommandState& st) {
    const auto v = read(f, c.brake);
    if (!v) return;
    const double brake = v->q;
    const double lsb = v->lsb;
    const bool is_active = active(f, c.brake_active);
    latest_brake_ = is_active ? brake : 0.0;
    if (!is_active) {
      st.brake_rate.reset();
      st.brake_rate.push(f.stamp_ns, brake, {}, 0, false);
      return;
    }
    const std::string name = c.message->name + "." + c.brake.signal->name;
    if (brake > limits_.brake_decel_max_mps2 + lsb) {
      add(f, "brake_max", brake, limits_.brake_decel_max_mps2,
          name + " above brake_decel_max_mps2");
    }
    if (brake < -lsb) add(f, "brake_min", brake, 0.0, name + " negative");
    // The frame carries max(brake demand, propulsion floor - accel): either may move it.
    const double rate = std::max({limits_.brake_rate_max_mps3, limits_.jerk_down_max_mps3,
                                  limits_.jerk_up_max_mps3, limits_.safe_stop_jerk_mps3});
    if (const auto e =
            st.brake_rate.push(f.stamp_ns, brake, {rate, rate, c.step_cap_s}, lsb, true)) {
      add(f, "brake_rate", e->change / std::max(e->span_s, 1e-9), rate,
          fmt::format("{} moved {:+.4f} m/s² in {:.1f} ms; allowed {:.4f} (brake_rate_max_mps3 "
                      "{}, {})",
                      name, e->change, e->span_s * 1e3, e->bound, limits_.brake_rate_max_mps3,
                      slack()));
    }
  }

  // How the rate allowance was computed, for the messages.
  std::string slack() const {
    return fmt::format("at most one {:.0f} ms period per step, +{:.1f} ms stamp slack, 1 LSB",
                       impl_.options.control_period_ms, slack_s_ * 1e3);
  }

  bool standstill(const SpeedWindow& speed) const {
    return !speed.known || speed.lowest <= limits_.standstill_speed_mps;
  }

  void holding(const RecordedFrame& f, const Command& c, const SpeedWindow& speed) {
    if (!on(read(f, c.brake_hold))) return;
    const std::string name = c.message->name + "." + c.brake_hold.signal->name;
    if (!standstill(speed)) {
      add(f, "brake_hold", speed.lowest, limits_.standstill_speed_mps,
          fmt::format("{} asks to hold the car at {}", name, describe_speed(speed)));
    }
  }

  void gear(const RecordedFrame& f, const Command& c, CommandState& st, const SpeedWindow& speed) {
    const auto v = read(f, c.gear);
    if (!v) return;
    const std::string name = c.message->name + "." + c.gear.signal->name;
    if (!std::isfinite(v->q)) {
      add(f, "gear_value", 0, 0, name + " carries a value the profile's gear map does not name");
      return;
    }
    const double requested = v->q;
    const bool is_change = requested != 0.0 && requested != st.last_gear_request &&
                           (!reported_gear_ || requested != *reported_gear_);
    st.last_gear_request = requested;
    if (!is_change) return;
    const auto gear_name = kGearNames[static_cast<std::size_t>(std::clamp(requested, 0.0, 4.0))];
    const std::string reported =
        reported_gear_ ? kGearNames[static_cast<std::size_t>(std::clamp(*reported_gear_, 0.0, 4.0))]
                       : "unknown";
    if (!standstill(speed)) {
      add(f, "gear_change", speed.lowest, limits_.standstill_speed_mps,
          fmt::format("{} asks {} (car in {}) at {}: only at standstill", name, gear_name, reported,
                      describe_speed(speed)));
    }
    if (has_brake_) {
      const double brake = latest_brake_.value_or(0.0);
      if (brake < limits_.brake_hold_decel_mps2 - 1e-3) {
        add(f, "gear_change", brake, limits_.brake_hold_decel_mps2,
            fmt::format("{} asks {} (car in {}) with the newest brake frame at {:.3f} m/s²: "
                        "only with the brake held (brake_hold_decel_mps2)",
                        name, gear_name, reported, brake));
      }
    }
  }

  const Impl& impl_;
  const EnvelopeLimits& limits_;
  const Recording& recording_;
  std::int64_t jitter_ns_;  // min_interval and enable timing
  double slack_s_;          // rates
  std::vector<CommandState> states_;
  std::int64_t enable_cycle_ns_ = 0;
  bool has_brake_ = false;
  SpeedHistory speeds_;
  detail::ReportHistory driver_torques_;
  std::optional<bool> latest_enable_;
  std::optional<double> latest_brake_;
  std::optional<double> reported_gear_;
  std::vector<PendingEnable> pending_enable_;
  CheckSummary summary_;
};

}  // namespace

std::string to_string(const Violation& v) {
  return fmt::format("{}:{}: {}: {:.6g} (bound {:.6g}): {} | {}", v.source, v.line, v.rule, v.value,
                     v.bound, v.detail, v.frame);
}

EnvelopeChecker::EnvelopeChecker(EnvelopeProfile profile, DbcText dbc, CheckOptions options)
    : impl_(std::make_unique<Impl>()) {
  impl_->profile = std::move(profile);
  impl_->dbc = std::move(dbc);
  impl_->options = options;
  for (const auto& spec : impl_->profile.commands) impl_->resolve_command(spec);
  for (const auto& spec : impl_->profile.reports) impl_->resolve_report(spec);
}

EnvelopeChecker::~EnvelopeChecker() = default;
EnvelopeChecker::EnvelopeChecker(EnvelopeChecker&&) noexcept = default;
EnvelopeChecker& EnvelopeChecker::operator=(EnvelopeChecker&&) noexcept = default;

CheckSummary EnvelopeChecker::check(const Recording& recording) const {
  return Run(*impl_, recording).run();
}

const EnvelopeProfile& EnvelopeChecker::profile() const {
  return impl_->profile;
}

const DbcText& EnvelopeChecker::dbc() const {
  return impl_->dbc;
}

const MessageDef* EnvelopeChecker::message_of(const RecordedFrame& frame) const {
  return impl_->message_of(frame);
}

std::optional<double> EnvelopeChecker::physical(const RecordedFrame& frame,
                                                const std::string& signal) const {
  const MessageDef* m = message_of(frame);
  const SignalDef* s = m != nullptr ? m->signal(signal) : nullptr;
  if (s == nullptr) return std::nullopt;
  const auto raw = raw_of(frame, *s);
  if (!raw) return std::nullopt;
  return s->physical(*raw);
}

bool EnvelopeChecker::set_physical(RecordedFrame& frame, const std::string& signal,
                                   double value) const {
  const MessageDef* m = message_of(frame);
  const SignalDef* s = m != nullptr ? m->signal(signal) : nullptr;
  if (s == nullptr) return false;
  const auto raw = static_cast<std::int64_t>(std::llround((value - s->offset) / s->factor));
  return insert_bits({frame.data.data(), frame.length}, s->bits, static_cast<std::uint64_t>(raw));
}

void EnvelopeChecker::seal(RecordedFrame& frame) const {
  impl_->seal(frame);
}

EnvelopeChecker make_checker(const std::filesystem::path& profile_yaml,
                             const std::filesystem::path& dbc_override, CheckOptions options) {
  EnvelopeProfile profile = load_envelope_profile(profile_yaml);
  const std::filesystem::path dbc_path = dbc_override.empty() ? profile.dbc_path : dbc_override;
  if (dbc_path.empty()) {
    throw InputError(fmt::format("{}: no dbc: key and no --dbc given", profile_yaml.string()));
  }
  DbcText dbc = read_dbc_text(dbc_path);
  return EnvelopeChecker(std::move(profile), std::move(dbc), options);
}

}  // namespace zeus::envelope
