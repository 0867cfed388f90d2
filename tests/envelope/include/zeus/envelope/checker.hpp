// The independent envelope checker: every command frame of a bus recording against the
// profile's envelope, decoded with this directory's own DBC reader, bit extraction and CRC
// (no zeus_dbc, zeus_vehicle(_adapter) or zeus_safety). Rules and tolerances:
// tests/envelope/README.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "zeus/envelope/dbc_text.hpp"
#include "zeus/envelope/profile.hpp"
#include "zeus/envelope/recording.hpp"

namespace zeus::envelope {

struct CheckOptions {
  // zeusd's control period (zeusd.yaml control.rate_hz, default 100 Hz): the safety core's dt
  // per step is at most this, so a late step never allows a bigger change.
  double control_period_ms = 10.0;
  // How much later than its step a frame may be stamped (zeusd stamps a frame after the step
  // that computed it; a step longer than a period is an overrun): slack on rates between frames
  // closer than their steps' periods. Negative: one control period.
  double stamp_slack_ms = -1.0;
  // Slack on the minimum interval between two frames of a message, which is judged on the
  // stamps (the wire) alone.
  double interval_jitter_ms = 2.0;
  // Rate limits are checked between every two frames of a run up to this far apart, so a
  // sustained excess smaller than the per-frame slack is still caught.
  double window_ms = 500.0;
  // A frame with a command id that zeusd received (marked R) is another sender on the bus:
  // counted and skipped by default, a violation with this set.
  bool foreign_is_violation = false;
};

struct Violation {
  std::string source;
  int line = 0;
  std::string frame;  // the frame as a candump -L line
  std::string rule;   // e.g. "checksum", "steer_rate" (README's table)
  double value = 0.0;
  double bound = 0.0;
  std::string detail;
};
// "bus.log:120: steer_rate: 0.0123 > 0.0046 (...) in (1797...) bench 061#... T"
std::string to_string(const Violation& violation);

struct CheckSummary {
  std::size_t frames = 0;
  std::size_t command_frames = 0;  // checked: zeusd's (or, unmarked, anyone's) command frames
  std::size_t report_frames = 0;
  std::size_t foreign_frames = 0;  // command ids zeusd received from another sender
  std::vector<Violation> violations;
};

class EnvelopeChecker {
 public:
  // Resolves every message and signal the profile names in the DBC; InputError if one is
  // missing or uses a checksum scheme the checker does not implement.
  EnvelopeChecker(EnvelopeProfile profile, DbcText dbc, CheckOptions options = {});
  ~EnvelopeChecker();
  EnvelopeChecker(EnvelopeChecker&&) noexcept;
  EnvelopeChecker& operator=(EnvelopeChecker&&) noexcept;

  CheckSummary check(const Recording& recording) const;

  const EnvelopeProfile& profile() const;
  const DbcText& dbc() const;
  // The profile message (command or report) a frame carries, or nullptr.
  const MessageDef* message_of(const RecordedFrame& frame) const;

  // For planting faults into recordings (tests): a signal's physical value, written with the
  // checker's own bit insertion; seal() recomputes the frame's checksum.
  std::optional<double> physical(const RecordedFrame& frame, const std::string& signal) const;
  bool set_physical(RecordedFrame& frame, const std::string& signal, double value) const;
  void seal(RecordedFrame& frame) const;

  struct Impl;  // resolved messages and signals (checker.cpp)

 private:
  std::unique_ptr<Impl> impl_;
};

// Loads profile + DBC (the profile's `dbc:` unless dbc_override is set).
EnvelopeChecker make_checker(const std::filesystem::path& profile_yaml,
                             const std::filesystem::path& dbc_override = {},
                             CheckOptions options = {});

}  // namespace zeus::envelope
