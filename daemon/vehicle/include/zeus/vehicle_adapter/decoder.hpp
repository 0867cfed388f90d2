// Feedback frames -> the safety core's VehicleReport and RX events (counter, checksum ok).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "zeus/dbc/can_frame.hpp"
#include "zeus/safety/feedback.hpp"
#include "zeus/vehicle/frames.hpp"
#include "zeus/vehicle/profile.hpp"
#include "zeus/vehicle/quantity.hpp"

namespace zeus::vehicle_adapter {

// Report quantities -> the core's report (the inverse, for the simulator, is
// vehicle::ReportFrameEncoder).
void apply_report_values(const vehicle::Profile& profile, const vehicle::ReportValues& values,
                         safety::VehicleReport& report);

class FeedbackDecoder {
 public:
  explicit FeedbackDecoder(const vehicle::Profile& profile);  // must outlive the decoder

  // A report frame: updates report() and returns the RX event (message = index into
  // Profile::reports == Config::rx). Other frames (not a report, remote, error) -> nullopt.
  // A report frame shorter than its message is not applied: nullopt, counted in malformed().
  std::optional<safety::RxEvent> decode(const dbc::CanFrame& frame, safety::TimeNs stamp_ns);

  const safety::VehicleReport& report() const { return report_; }
  const vehicle::ReportValues& values() const { return frames_.values(); }
  std::uint64_t malformed() const { return malformed_; }
  const std::string& last_error() const { return last_error_; }

 private:
  const vehicle::Profile* profile_;
  vehicle::ReportFrameDecoder frames_;
  std::vector<std::vector<int>> fault_bit_;  // per report, per field: its dbw_fault_bits bit
  safety::VehicleReport report_{};
  std::uint64_t malformed_ = 0;
  std::string last_error_;
};

}  // namespace zeus::vehicle_adapter
