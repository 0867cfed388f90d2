// A vehicle profile as the safety core sees it: the car's frame mapping (zeus/vehicle) plus the
// core's Limits, which the same YAML file states in `limits:`, `longitudinal:` (the split
// between powertrain and friction brake) and `hooks:` (the steering-torque rule of
// torque-steered cars). Loaded once and validated with the core's own rules, errors naming
// file:line:col, key and value.
#pragma once

#include <filesystem>
#include <vector>

#include "zeus/dbc/result.hpp"
#include "zeus/safety/actuation.hpp"
#include "zeus/safety/core.hpp"
#include "zeus/safety/feedback.hpp"
#include "zeus/safety/limits.hpp"
#include "zeus/vehicle/profile.hpp"

namespace zeus::vehicle_adapter {

struct SafetyProfile {
  vehicle::Profile car;
  // The safety core's limits, including what shapes frames: `longitudinal.propulsion_min_mps2`
  // and the `steer_torque_from_angle` hook (torque-steered cars) configure Limits too.
  safety::Limits limits;

  // The car's command messages as the core's TX whitelist (id, length, allowed rate).
  std::vector<safety::TxMessage> tx_whitelist() const;
  // The car's report messages as the core's RX checks (period, counter, checksum).
  std::vector<safety::RxMessage> rx_messages() const;
  // The core's configuration for this car at `period_ns`: limits, RX checks, TX whitelist.
  // The caller adds the frame encoder and command decoder it owns (and any health rules).
  safety::Config core_config(safety::TimeNs period_ns) const;
};

// Loads the car's side (vehicle::load_profile), then the core's sections, and validates the
// whole with safety::validate(). Errors read "file:line:col: key: problem (value)".
dbc::Result<SafetyProfile> load_profile(const std::filesystem::path& yaml_path,
                                        const vehicle::LoadOptions& options = {});

}  // namespace zeus::vehicle_adapter
