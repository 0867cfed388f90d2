// Test helper: zeus_dbw frames built with the checker's own bit insertion and CRC, the way
// zeusd's encoder schedules them (each command at its DBC cycle on a 10 ms step), and helpers
// to find frames and the rules a check reported.
#pragma once

#include <algorithm>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "zeus/envelope/checker.hpp"

namespace zeus::envelope::test {

struct StepValues {
  bool enable = true;
  double steer_rad = 0.0;
  double accel_mps2 = 0.0;  // propulsion as sent
  double brake_mps2 = 0.0;
  bool hold = false;
  int gear = 0;  // raw GearRequest
};

class SyntheticBus {
 public:
  explicit SyntheticBus(const EnvelopeChecker& checker) : checker_(checker) {
    recording_.source = "synthetic.log";
  }

  // One zeusd step: the command frames due at this cycle, in the profile's order.
  void step(std::int64_t stamp_ns, const StepValues& v) {
    const auto on = [&](bool b) { return b ? 1.0 : 0.0; };
    if (cycle_ % 2 == 0) {
      emit("DBW_EnableCmd", stamp_ns, {{"EnableRequest", on(v.enable)}});
    }
    emit("DBW_SteeringCmd", stamp_ns,
         {{"SteerAngleCmd", v.steer_rad},
          {"SteerRateLimit", 0.6},
          {"SteerCmdActive", on(v.enable)}});
    emit("DBW_AccelCmd", stamp_ns, {{"AccelCmd", v.accel_mps2}, {"LongCmdActive", on(v.enable)}});
    if (cycle_ % 2 == 0) {
      emit("DBW_BrakeCmd", stamp_ns,
           {{"BrakeDecelCmd", v.brake_mps2},
            {"BrakeHold", on(v.hold)},
            {"BrakeCmdActive", on(v.enable)}});
    }
    if (cycle_ % 5 == 0) emit("DBW_GearCmd", stamp_ns, {{"GearRequest", v.gear}});
    ++cycle_;
  }

  // What the ECU reports (received by zeusd).
  void speed(std::int64_t stamp_ns, double speed_mps) {
    emit("DBW_SpeedReport", stamp_ns, {{"VehicleSpeed", speed_mps}}, Direction::kReceived);
  }
  void gear_report(std::int64_t stamp_ns, int gear) {
    emit("DBW_GearReport", stamp_ns, {{"Gear", gear}}, Direction::kReceived);
  }

  void emit(const std::string& message, std::int64_t stamp_ns,
            const std::map<std::string, double>& values,
            Direction direction = Direction::kTransmitted) {
    const MessageDef* m = checker_.dbc().find(message);
    RecordedFrame f;
    f.stamp_ns = stamp_ns;
    f.interface = "bench";
    f.id = m->id;
    f.length = static_cast<std::uint8_t>(m->length);
    f.direction = direction;
    for (const auto& [signal, value] : values) checker_.set_physical(f, signal, value);
    checker_.set_physical(f, "Counter", static_cast<double>(counters_[message]++ % 16));
    checker_.seal(f);
    f.line = static_cast<int>(recording_.frames.size()) + 1;
    recording_.frames.push_back(f);
  }

  Recording& recording() { return recording_; }

 private:
  const EnvelopeChecker& checker_;
  Recording recording_;
  std::map<std::string, int> counters_;
  std::uint64_t cycle_ = 0;
};

inline std::vector<std::size_t> frames_of(const EnvelopeChecker& checker, const Recording& r,
                                          const std::string& message) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < r.frames.size(); ++i) {
    const MessageDef* m = checker.message_of(r.frames[i]);
    if (m != nullptr && m->name == message) out.push_back(i);
  }
  return out;
}

inline std::set<std::string> rules_at(const CheckSummary& s, int line) {
  std::set<std::string> rules;
  for (const auto& v : s.violations) {
    if (v.line == line) rules.insert(v.rule);
  }
  return rules;
}

inline std::set<std::string> all_rules(const CheckSummary& s) {
  std::set<std::string> rules;
  for (const auto& v : s.violations) rules.insert(v.rule);
  return rules;
}

inline std::string listing(const CheckSummary& s, std::size_t max = 20) {
  std::string out;
  for (std::size_t i = 0; i < s.violations.size() && i < max; ++i) {
    out += to_string(s.violations[i]) + "\n";
  }
  return out;
}

// Re-numbers lines after frames were inserted or removed (as write + read would).
inline void renumber(Recording& r) {
  for (std::size_t i = 0; i < r.frames.size(); ++i) r.frames[i].line = static_cast<int>(i) + 1;
}

}  // namespace zeus::envelope::test
