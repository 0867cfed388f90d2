#include "zeus/vehicle/quantity.hpp"

#include <array>

namespace zeus::vehicle {
namespace {

constexpr std::array<std::string_view, kCommandQuantityCount> kCommandNames = {
    "enable",       "steer_active",           "long_active",
    "brake_active", "steer_angle_rad",        "steer_torque",
    "accel_mps2",   "propulsion_mps2",        "brake_decel_mps2",
    "brake_hold",   "standstill_hold",        "brake_state",
    "gear",         "steer_rate_limit_radps",
};

constexpr std::array<std::string_view, kReportQuantityCount> kReportNames = {
    "speed_mps",
    "steer_angle_rad",
    "steer_rate_radps",
    "driver_torque_nm",
    "wheel_speed_fl_mps",
    "wheel_speed_fr_mps",
    "wheel_speed_rl_mps",
    "wheel_speed_rr_mps",
    "accel_pedal",
    "brake_pedal",
    "gear",
    "dbw_enabled",
    "override_steer",
    "override_accel",
    "override_brake",
    "fault",
    "long_accel_mps2",
    "yaw_rate_radps",
    "brake_pressure_bar",
    "steer_enabled",
    "long_enabled",
    "brake_enabled",
    "gear_rejected",
    "gear_reject_reason",
    "ecu_state",
};

template <class E, std::size_t N>
std::optional<E> parse(const std::array<std::string_view, N>& names, std::string_view name) {
  for (std::size_t i = 0; i < N; ++i) {
    if (names[i] == name) return static_cast<E>(i);
  }
  return std::nullopt;
}

}  // namespace

std::string_view to_string(CommandQuantity q) {
  return kCommandNames[static_cast<std::size_t>(q)];
}
std::string_view to_string(ReportQuantity q) {
  return kReportNames[static_cast<std::size_t>(q)];
}

std::optional<CommandQuantity> parse_command_quantity(std::string_view name) {
  return parse<CommandQuantity>(kCommandNames, name);
}
std::optional<ReportQuantity> parse_report_quantity(std::string_view name) {
  return parse<ReportQuantity>(kReportNames, name);
}

}  // namespace zeus::vehicle
