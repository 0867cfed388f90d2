// The values a report carried around a command frame (speed, driver torque). zeusd's recording
// lists frames in the order zeusd handled them, so the value its step used for a frame is one
// of the reports recorded between the previous frame of that message and this one, or the one
// in force before (and, for margin, the one before that). Rules take the most permissive of
// those, so a legitimate frame never fails on which report the step saw.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <vector>

namespace zeus::envelope::detail {

struct ReportWindow {
  bool known = false;
  double lowest = 0.0;   // min |value| less one LSB, >= 0
  double highest = 0.0;  // max |value| plus one LSB
  double min = 0.0;      // signed, less one LSB
  double max = 0.0;      // signed, plus one LSB
};
using SpeedWindow = ReportWindow;

class ReportHistory {
 public:
  void push(std::size_t frame_index, double value, double lsb) {
    samples_.push_back({frame_index, value, lsb});
  }

  ReportWindow window(std::optional<std::size_t> previous_frame, std::size_t frame) const {
    const auto by_index = [](const Sample& s, std::size_t i) { return s.index < i; };
    const auto end = std::lower_bound(samples_.begin(), samples_.end(), frame, by_index);
    auto begin =
        previous_frame ? std::lower_bound(samples_.begin(), end, *previous_frame, by_index) : end;
    for (int k = 0; k < 2 && begin != samples_.begin(); ++k) --begin;
    ReportWindow w;
    if (begin == end) return w;
    w.known = true;
    w.lowest = std::fabs(begin->value);
    w.min = begin->value;
    w.max = begin->value;
    for (auto it = begin; it != end; ++it) {
      w.lowest = std::min(w.lowest, std::max(0.0, std::fabs(it->value) - it->lsb));
      w.highest = std::max(w.highest, std::fabs(it->value) + it->lsb);
      w.min = std::min(w.min, it->value - it->lsb);
      w.max = std::max(w.max, it->value + it->lsb);
    }
    return w;
  }

 private:
  struct Sample {
    std::size_t index;
    double value;
    double lsb;
  };
  std::vector<Sample> samples_;
};
using SpeedHistory = ReportHistory;

}  // namespace zeus::envelope::detail
