#include "view.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "zeus/interface/text.hpp"

namespace zeus::zeusctl {

namespace {
std::string age(double s) {
  return s < 0 ? "never" : fmt::format("{:.0f} ms", s * 1e3);
}

// No "-0.000" for a value that is zero but for rounding.
double shown(double v) {
  return std::abs(v) < 1e-12 ? 0.0 : v;
}

std::string pose_line(const interface::Transform& t) {
  const auto m = t.matrix();
  constexpr double kDeg = 180.0 / std::numbers::pi;
  const double roll = std::atan2(m[2][1], m[2][2]);
  const double pitch = std::asin(std::clamp(-m[2][0], -1.0, 1.0));
  const double yaw = std::atan2(m[1][0], m[0][0]);
  const auto& p = t.translation_m;
  const auto& q = t.rotation_xyzw;
  return fmt::format(
      "translation [{:.4f}, {:.4f}, {:.4f}] m  rotation_xyzw [{:.6f}, {:.6f}, {:.6f}, {:.6f}]  "
      "rpy [{:.3f}, {:.3f}, {:.3f}] deg",
      shown(p[0]), shown(p[1]), shown(p[2]), shown(q[0]), shown(q[1]), shown(q[2]), shown(q[3]),
      shown(roll * kDeg), shown(pitch * kDeg), shown(yaw * kDeg));
}
}  // namespace

std::string render_transforms(const std::vector<interface::StaticTransform>& transforms) {
  using interface::printable;
  if (transforms.empty())
    return "tf_static   (none received: zeusd publishes none, or is not running)\n";
  std::string out = fmt::format("tf_static   {} transform{} (pose of child in parent)\n",
                                transforms.size(), transforms.size() == 1 ? "" : "s");
  for (const auto& t : transforms) {
    out += fmt::format("  {} -> {}\n    {}\n", printable(t.parent, 64), printable(t.child, 64),
                       pose_line(t.transform));
  }
  return out;
}

std::string render_lookup(const std::string& parent, const std::string& child,
                          const interface::Transform& transform) {
  using interface::printable;
  std::string out =
      fmt::format("{} in {} (p_{} = T * p_{})\n  {}\n", printable(child, 64), printable(parent, 64),
                  printable(parent, 64), printable(child, 64), pose_line(transform));
  for (const auto& row : transform.matrix()) {
    out += fmt::format("  [{:12.9f} {:12.9f} {:12.9f} {:12.9f}]\n", shown(row[0]), shown(row[1]),
                       shown(row[2]), shown(row[3]));
  }
  return out;
}

std::string render_status(const std::optional<client::Status>& status,
                          const std::optional<client::VehicleState>& state, std::int64_t now_ns,
                          const std::string& self_id, const std::string& supervisor) {
  using interface::printable;
  std::string out;
  if (!status) {
    out += "supervisor  (no status received: is zeusd running on this DDS domain?)\n";
  } else {
    const auto& s = *status;
    out += fmt::format(
        "supervisor  {:<10} status age {}  {}\n", safety::to_string(s.mode),
        age(static_cast<double>(now_ns - s.stamp_ns) / 1e9),
        s.feedback_complete ? "car heard" : "waiting for every report message (arm refused)");
    const std::string who =
        s.commander_id.empty()
            ? std::string("none")
            : fmt::format("{}{} ({}){}", printable(s.commander_name, 64),
                          s.commander_subject.empty()
                              ? std::string()
                              : fmt::format(", identity '{}'", printable(s.commander_subject, 64)),
                          s.commander_id.substr(0, 12),
                          s.commander_id == self_id ? " = this zeusctl" : "");
    out += fmt::format("commander   {}\n", who);
    if (!supervisor.empty()) out += fmt::format("zeusd       {}\n", supervisor);
    out += fmt::format("commands    {} accepted, last {} ago (timeout {:.0f} ms)\n",
                       s.commands_accepted, age(s.command_age_s), s.command_timeout_s * 1e3);
    out +=
        fmt::format("rejected    not-commander {}  stale {}  replayed {}  future {}  invalid {}\n",
                    s.rejected_not_commander, s.rejected_stale, s.rejected_replayed,
                    s.rejected_future, s.rejected_invalid);
    out += fmt::format("link        liveliness lost {}  deadline missed {}  clamp events {}\n",
                       s.liveliness_lost, s.deadline_missed, s.clamp_events);
    if (!s.last_rejection.empty()) {
      out += fmt::format("last reject {}\n", printable(s.last_rejection));
    }
    out += "faults      ";
    if (s.faults.empty()) out += "none";
    for (std::size_t i = 0; i < s.faults.size(); ++i) {
      out += (i ? ", " : "") + printable(s.faults[i], 32);
    }
    out += "\n";
    if (!s.sensors.empty()) {
      out += fmt::format("{:<16}{:<10}{:>10}{:>10}{:>10}{:>8}{:>8}\n", "sensor", "status",
                         "rate Hz", "expect", "age", "errors", "drops");
      for (const auto& x : s.sensors) {
        out += fmt::format("{:<16}{:<10}{:>10.1f}{:>10.1f}{:>10}{:>8}{:>8}\n",
                           printable(x.name, 64), printable(x.status, 16), x.measured_rate_hz,
                           x.expected_rate_hz, age(x.age_s), x.errors, x.drops);
      }
    }
  }
  if (!state) {
    out += "vehicle     (no state received)\n";
  } else {
    const auto& v = *state;
    out += fmt::format(
        "vehicle     speed {:.2f} m/s  steering {:.2f} deg ({:.2f} deg/s)  gear {}\n", v.speed_mps,
        v.steer_rad * 180.0 / M_PI, v.steer_rate_radps * 180.0 / M_PI, vehicle::to_string(v.gear));
    out += fmt::format("            throttle {:.2f}  brake {:.2f}  by-wire {}{}{}\n",
                       v.throttle_fraction, v.brake_fraction, v.bywire_enabled ? "on" : "off",
                       v.bywire_fault ? "  ECU FAULT" : "",
                       v.driver_override ? "  DRIVER OVERRIDE" : "");
  }
  return out;
}

}  // namespace zeus::zeusctl
