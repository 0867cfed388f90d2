// The speeds reported around a command frame. zeusd's recording lists frames in the order zeusd
// handled them, so the speed its step used for a frame is one of the reports recorded between
// the previous frame of that message and this one, or the one in force before (and, for
// margin, the one before that). The checker takes the lowest |speed| of those: the most
// permissive choice, so a legitimate frame never fails on which report the step saw.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <vector>

namespace zeus::envelope::detail {

struct SpeedWindow {
  bool known = false;
  double lowest = 0.0;   // min |speed| less one LSB, >= 0
  double highest = 0.0;  // max |speed| plus one LSB
};

class SpeedHistory {
 public:
  void push(std::size_t frame_index, double speed_mps, double lsb) {
    samples_.push_back({frame_index, std::fabs(speed_mps), lsb});
  }

  SpeedWindow window(std::optional<std::size_t> previous_frame, std::size_t frame) const {
    const auto by_index = [](const Sample& s, std::size_t i) { return s.index < i; };
    const auto end = std::lower_bound(samples_.begin(), samples_.end(), frame, by_index);
    auto begin =
        previous_frame ? std::lower_bound(samples_.begin(), end, *previous_frame, by_index) : end;
    for (int k = 0; k < 2 && begin != samples_.begin(); ++k) --begin;
    SpeedWindow w;
    if (begin == end) return w;
    w.known = true;
    w.lowest = begin->speed;
    for (auto it = begin; it != end; ++it) {
      w.lowest = std::min(w.lowest, std::max(0.0, it->speed - it->lsb));
      w.highest = std::max(w.highest, it->speed + it->lsb);
    }
    return w;
  }

 private:
  struct Sample {
    std::size_t index;
    double speed;
    double lsb;
  };
  std::vector<Sample> samples_;
};

}  // namespace zeus::envelope::detail
