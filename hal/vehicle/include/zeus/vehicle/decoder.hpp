// Feedback frames -> the safety core's VehicleReport and RX events (counter, checksum ok).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "zeus/dbc/can_frame.hpp"
#include "zeus/dbc/codec.hpp"
#include "zeus/safety/feedback.hpp"
#include "zeus/vehicle/profile.hpp"

namespace zeus::vehicle {

using ReportValues = std::array<double, kReportQuantityCount>;

// Report quantities -> the core's report (the inverse, for the simulator, is in ecu.hpp).
void apply_report_values(const Profile& profile, const ReportValues& values,
                         safety::VehicleReport& report);

// Which profile message a frame is, in O(1) for standard ids.
class MessageIndex {
 public:
  explicit MessageIndex(const std::vector<MessageSpec>& specs);
  std::optional<std::size_t> find(const dbc::CanFrame& frame) const;

 private:
  std::array<std::int8_t, 2048> standard_{};  // -1 none, else index
  std::vector<std::pair<std::uint32_t, std::size_t>> extended_;
};

class FeedbackDecoder {
 public:
  explicit FeedbackDecoder(const Profile& profile);  // profile must outlive the decoder

  // A report frame: updates report() and returns the RX event (message = index into
  // Profile::reports == Config::rx). Other frames (not a report, remote, error) -> nullopt.
  // A report frame shorter than its message is not applied: nullopt, counted in malformed().
  std::optional<safety::RxEvent> decode(const dbc::CanFrame& frame, safety::TimeNs stamp_ns);

  const safety::VehicleReport& report() const { return report_; }
  const ReportValues& values() const { return values_; }
  std::uint64_t malformed() const { return malformed_; }
  const std::string& last_error() const { return last_error_; }

 private:
  const Profile* profile_;
  MessageIndex index_;
  ReportValues values_{};
  std::vector<std::vector<int>> fault_bit_;  // per report, per field: its dbw_fault_bits bit
  safety::VehicleReport report_{};
  std::uint64_t malformed_ = 0;
  std::string last_error_;
};

}  // namespace zeus::vehicle
