// Rate, age, errors and drops of one driver, from sample times passed in (pure, testable with
// a fake clock). Stale after 2x the expected period without a sample (zeus::hal rule);
// degraded while samples arrive at under 80 % of the expected rate over the last second, or
// errors are fresh (< 1 s old).
#pragma once

#include <cstdint>
#include <deque>
#include <string>

#include "zeus/hal/health.hpp"

namespace zeus::gnss {

class HealthTracker {
 public:
  HealthTracker(std::string name, double expected_rate_hz);

  void on_sample(std::int64_t now_ns);
  // Cumulative counters from the decoder/transport; an increase marks errors as fresh.
  void set_counters(std::int64_t now_ns, std::uint64_t errors, std::uint64_t drops);
  void set_detail(std::string detail) { detail_ = std::move(detail); }
  zeus::hal::DriverHealth snapshot(std::int64_t now_ns) const;

 private:
  std::string name_;
  double expected_rate_hz_;
  std::deque<std::int64_t> recent_ns_;  // sample times within the last second
  std::int64_t first_sample_ns_ = 0;
  std::int64_t last_sample_ns_ = 0;
  std::uint64_t samples_ = 0;
  std::uint64_t errors_ = 0;
  std::uint64_t drops_ = 0;
  std::int64_t last_error_ns_ = 0;
  std::string detail_;
};

}  // namespace zeus::gnss
