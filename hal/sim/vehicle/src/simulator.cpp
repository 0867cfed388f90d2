#include "zeus/sim_vehicle/simulator.hpp"

#include <fmt/format.h>

#include <cmath>

#include "zeus/can/error_frame.hpp"
#include "zeus/dbc/codec.hpp"

namespace zeus::sim_vehicle {
namespace {

using nlohmann::json;

std::optional<can::BusState> parse_bus_state(const std::string& name) {
  if (name == "error_warning") return can::BusState::kErrorWarning;
  if (name == "error_passive") return can::BusState::kErrorPassive;
  if (name == "bus_off") return can::BusState::kBusOff;
  if (name == "error_active") return can::BusState::kErrorActive;
  return std::nullopt;
}

json error(const std::string& message) {
  return {{"ok", false}, {"error", message}};
}

// A number field of a request: absent -> fallback; present but not a finite number -> error.
std::optional<double> number(const json& request, const char* key, double fallback,
                             std::string& problem) {
  if (!request.contains(key)) return fallback;
  const auto& v = request.at(key);
  if (!v.is_number() || !std::isfinite(v.get<double>())) {
    problem = fmt::format("'{}' must be a finite number, found {}", key, v.dump());
    return std::nullopt;
  }
  return v.get<double>();
}

std::int64_t until(std::int64_t now_ns, double duration_s) {
  return duration_s > 0.0 ? now_ns + static_cast<std::int64_t>(std::llround(duration_s * 1e9)) : -1;
}

json fault_names(std::uint32_t bits) {
  static constexpr const char* kNames[] = {"generic", "steer",       "accel",       "brake",
                                           "gear",    "cmd_timeout", "cmd_counter", "cmd_checksum"};
  json out = json::array();
  for (unsigned i = 0; i < 8; ++i) {
    if ((bits >> i) & 1U) out.push_back(kNames[i]);
  }
  return out;
}

}  // namespace

Simulator::Simulator(const vehicle::Profile& profile, SimOptions options, std::int64_t start_ns)
    : profile_(&profile),
      model_(options.vehicle),
      ecu_(profile, options.ecu),
      reports_(profile),
      next_due_ns_(profile.reports.size(), start_ns),
      counters_(profile.reports.size(), 0),
      start_ns_(start_ns),
      now_ns_(start_ns) {
  auto state = model_.state();
  state.gear = options.initial_gear;
  state.speed_mps = options.initial_gear == Gear::kPark ? 0.0 : options.initial_speed_mps;
  model_.set_state(state);
  injection_.silenced.assign(profile.reports.size(), false);
  injection_.bad_counter.assign(profile.reports.size(), 0);
  injection_.bad_checksum.assign(profile.reports.size(), 0);
}

std::optional<std::size_t> Simulator::report_index(const std::string& name) const {
  for (std::size_t i = 0; i < profile_->reports.size(); ++i) {
    if (profile_->reports[i].name == name) return i;
  }
  return std::nullopt;
}

void Simulator::on_frame(const dbc::CanFrame& frame, std::int64_t now_ns) {
  ++frames_received_;
  ecu_.on_frame(frame, now_ns);
}

void Simulator::expire_injections(std::int64_t now_ns) {
  if (injection_.driver_until_ns >= 0 && now_ns >= injection_.driver_until_ns) {
    injection_.driver = {};
    injection_.driver_until_ns = -1;
  }
  if (injection_.silence_until_ns >= 0 && now_ns >= injection_.silence_until_ns) {
    injection_.silence_all = false;
    injection_.silenced.assign(injection_.silenced.size(), false);
    injection_.silence_until_ns = -1;
  }
}

void Simulator::advance(std::int64_t now_ns, std::vector<dbc::CanFrame>& out) {
  if (now_ns <= now_ns_) return;
  expire_injections(now_ns);
  const double dt_s = static_cast<double>(now_ns - now_ns_) * 1e-9;
  ecu_.update(now_ns, injection_.driver);
  model_.step(ecu_.request(), injection_.driver, dt_s);
  now_ns_ = now_ns;

  while (injection_.error_frames > 0) {
    out.push_back(injection_.protocol_errors
                      ? can::make_protocol_error_frame()
                      : can::make_state_error_frame(injection_.error_state, 136, 0));
    --injection_.error_frames;
  }
  const auto values = ecu_.report_values(model_.state(), injection_.driver, model_.params());
  for (std::size_t i = 0; i < profile_->reports.size(); ++i) {
    if (now_ns < next_due_ns_[i]) continue;
    const auto& spec = profile_->reports[i];
    // Keep the cadence; after a stall (or silence) restart it rather than bursting.
    next_due_ns_[i] += spec.cycle_ns;
    if (next_due_ns_[i] <= now_ns) next_due_ns_[i] = now_ns + spec.cycle_ns;
    if (injection_.silence_all || injection_.silenced[i]) continue;

    const std::uint64_t modulus = spec.counter_modulus == 0 ? 1 : spec.counter_modulus;
    std::uint64_t counter = counters_[i];
    if (injection_.bad_counter[i] > 0) {
      --injection_.bad_counter[i];  // counter stays stuck: the receiver sees a repeat
      counter = (counter + modulus - 1) % modulus;
    } else {
      counters_[i] = (counters_[i] + 1) % modulus;
    }
    auto frame = reports_.encode(i, values, ecu_.reported_faults(), counter);
    if (injection_.bad_checksum[i] > 0 && !spec.checksum_signal.empty()) {
      --injection_.bad_checksum[i];
      const auto& m = *spec.message;
      const auto index = *m.signal_index(spec.checksum_signal);
      const auto raw = dbc::extract_raw(m, index, frame.payload());
      dbc::insert_raw(m, index, raw ^ 1U, frame.payload());
    }
    out.push_back(frame);
    ++frames_sent_;
  }
}

json Simulator::handle(const json& request, std::int64_t now_ns) {
  if (!request.is_object() || !request.contains("cmd") || !request["cmd"].is_string()) {
    return error("a request is a JSON object with a string 'cmd'");
  }
  const auto cmd = request["cmd"].get<std::string>();
  std::string problem;
  // Which report messages a request targets: "message": "Name" or all of them.
  std::vector<std::size_t> targets;
  if (request.contains("message")) {
    if (!request["message"].is_string()) return error("'message' must be a report name");
    const auto i = report_index(request["message"].get<std::string>());
    if (!i)
      return error(fmt::format("no report message '{}' in profile {}",
                               request["message"].get<std::string>(), profile_->name));
    targets.push_back(*i);
  } else {
    for (std::size_t i = 0; i < profile_->reports.size(); ++i) targets.push_back(i);
  }

  if (cmd == "state") return {{"ok", true}, {"state", state_json()}};
  if (cmd == "override") {
    const auto torque = number(request, "steer_torque_nm", 0.0, problem);
    const auto accel = number(request, "accel_pedal_pct", 0.0, problem);
    const auto brake = number(request, "brake_pedal_pct", 0.0, problem);
    const auto duration = number(request, "duration_s", 0.0, problem);
    if (!torque || !accel || !brake || !duration) return error(problem);
    injection_.driver = {*torque, *accel, *brake};
    injection_.driver_until_ns = until(now_ns, *duration);
    return {{"ok", true}};
  }
  if (cmd == "silence") {
    const auto duration = number(request, "duration_s", 0.0, problem);
    if (!duration) return error(problem);
    if (request.contains("message")) {
      injection_.silenced[targets.front()] = true;
    } else {
      injection_.silence_all = true;
    }
    injection_.silence_until_ns = until(now_ns, *duration);
    return {{"ok", true}};
  }
  if (cmd == "bad_counter" || cmd == "bad_checksum") {
    const auto frames = number(request, "frames", 1.0, problem);
    if (!frames) return error(problem);
    if (*frames < 1.0 || *frames > 1e6) return error("'frames' must be in 1..1000000");
    for (const auto i : targets) {
      (cmd == "bad_counter" ? injection_.bad_counter : injection_.bad_checksum)[i] =
          static_cast<int>(*frames);
    }
    return {{"ok", true}};
  }
  if (cmd == "error_frames") {
    const auto count = number(request, "count", 1.0, problem);
    if (!count) return error(problem);
    if (*count < 1.0 || *count > 1000.0) return error("'count' must be in 1..1000");
    const auto kind = request.value("kind", std::string("state"));
    if (kind != "state" && kind != "protocol") {
      return error(fmt::format("unknown error frame kind '{}' (state, protocol)", kind));
    }
    if (kind == "protocol" && request.contains("state")) {
      return error("'state' is for kind 'state': a protocol error frame changes no state");
    }
    const auto state_name = request.value("state", std::string("error_passive"));
    const auto state = parse_bus_state(state_name);
    if (!state) {
      return error(
          fmt::format("unknown bus state '{}' (error_active, error_warning, "
                      "error_passive, bus_off)",
                      state_name));
    }
    injection_.error_frames = static_cast<int>(*count);
    injection_.error_state = *state;
    injection_.protocol_errors = kind == "protocol";
    return {{"ok", true}};
  }
  if (cmd == "ecu_fault") {
    const auto kind_name = request.value("kind", std::string("generic"));
    const auto kind = vehicle::parse_fault_kind(kind_name);
    if (!kind) return error(fmt::format("unknown fault kind '{}'", kind_name));
    // A fault no report field carries would change nothing a receiver can see.
    const std::string carried = carried_fault_kinds();
    if (!carries_fault(*kind)) {
      return error(fmt::format("profile {} has no report field carrying fault kind '{}' ({})",
                               profile_->name, kind_name,
                               carried.empty() ? "it reports no faults" : "it carries " + carried));
    }
    ecu_.inject_faults(1U << static_cast<unsigned>(*kind));
    return {{"ok", true}};
  }
  if (cmd == "ignore_enable") {
    ecu_.ignore_enable(true);
    return {{"ok", true}};
  }
  if (cmd == "clear") {
    const auto size = profile_->reports.size();
    injection_ = Injection{};
    injection_.silenced.assign(size, false);
    injection_.bad_counter.assign(size, 0);
    injection_.bad_checksum.assign(size, 0);
    ecu_.clear_injected_faults();
    ecu_.ignore_enable(false);
    return {{"ok", true}};
  }
  if (cmd == "set_state") {
    auto s = model_.state();
    const auto speed = number(request, "speed_mps", s.speed_mps, problem);
    const auto x = number(request, "x_m", s.x_m, problem);
    const auto y = number(request, "y_m", s.y_m, problem);
    const auto yaw = number(request, "yaw_rad", s.yaw_rad, problem);
    if (!speed || !x || !y || !yaw) return error(problem);
    if (request.contains("gear")) {
      const auto gear = vehicle::parse_gear(request.value("gear", std::string()));
      if (!gear || *gear == Gear::kNone) {
        return error("'gear' must be park, reverse, neutral or drive");
      }
      s.gear = *gear;
    }
    s.speed_mps = s.gear == Gear::kPark ? 0.0 : *speed;
    s.x_m = *x;
    s.y_m = *y;
    s.yaw_rad = *yaw;
    model_.set_state(s);
    return {{"ok", true}};
  }
  return error(
      fmt::format("unknown cmd '{}' (state, override, silence, bad_counter, "
                  "bad_checksum, error_frames, ecu_fault, ignore_enable, clear, set_state, step, "
                  "quit)",
                  cmd));
}

bool Simulator::carries_fault(vehicle::FaultKind kind) const {
  for (const auto& spec : profile_->reports) {
    for (const auto& field : spec.fields) {
      if (field.quantity == static_cast<int>(vehicle::ReportQuantity::kFault) &&
          field.fault == kind) {
        return true;
      }
    }
  }
  return false;
}

std::string Simulator::carried_fault_kinds() const {
  std::string out;
  for (unsigned i = 0; i <= static_cast<unsigned>(vehicle::FaultKind::kCmdChecksum); ++i) {
    const auto kind = static_cast<vehicle::FaultKind>(i);
    if (!carries_fault(kind)) continue;
    out += (out.empty() ? "" : ", ") + std::string(vehicle::to_string(kind));
  }
  return out;
}

json Simulator::state_json() const {
  const auto& s = model_.state();
  const auto& e = ecu_.status();
  const auto req = ecu_.request();
  return {
      {"t_s", static_cast<double>(now_ns_ - start_ns_) * 1e-9},
      {"x_m", s.x_m},
      {"y_m", s.y_m},
      {"yaw_rad", s.yaw_rad},
      {"speed_mps", s.speed_mps},
      {"accel_mps2", s.accel_mps2},
      {"yaw_rate_radps", s.yaw_rate_radps},
      {"steer_rad", s.steer_rad},
      {"steer_rate_radps", s.steer_rate_radps},
      {"brake_mps2", s.brake_mps2},
      {"propulsion_mps2", s.propulsion_mps2},
      {"gear", vehicle::gear_word(s.gear)},
      {"standstill", model_.at_standstill()},
      {"distance_m", s.distance_m},
      {"ecu",
       {{"state", to_string(e.state)},
        {"enabled", e.enabled},
        {"faults", fault_names(ecu_.reported_faults())},
        {"override",
         {{"steer", e.override_steer}, {"accel", e.override_accel}, {"brake", e.override_brake}}},
        {"commands_ok", e.commands_ok},
        {"bad_counter", e.commands_bad_counter},
        {"bad_checksum", e.commands_bad_checksum},
        {"bad_length", e.commands_bad_length},
        {"timeouts", e.timeouts},
        {"disengagements", e.disengagements},
        {"last_event", e.last_event}}},
      {"request",
       {{"steer_active", req.steer_active},
        {"steer_angle_rad", req.steer_angle_rad},
        {"long_active", req.long_active},
        {"accel_mps2", req.accel_mps2},
        {"brake_active", req.brake_active},
        {"brake_decel_mps2", req.brake_decel_mps2},
        {"brake_hold", req.brake_hold},
        {"gear", vehicle::gear_word(req.gear_request)}}},
      {"driver",
       {{"steer_torque_nm", injection_.driver.steer_torque_nm},
        {"accel_pedal_pct", injection_.driver.accel_pedal_pct},
        {"brake_pedal_pct", injection_.driver.brake_pedal_pct}}},
      {"frames_sent", frames_sent_},
      {"frames_received", frames_received_},
  };
}

}  // namespace zeus::sim_vehicle
