#include "zeus/gnss/health_tracker.hpp"

namespace zeus::gnss {
namespace {
constexpr std::int64_t kWindowNs = 1'000'000'000;
}

HealthTracker::HealthTracker(std::string name, double expected_rate_hz)
    : name_(std::move(name)), expected_rate_hz_(expected_rate_hz) {}

void HealthTracker::on_sample(std::int64_t now_ns) {
  if (samples_ == 0) first_sample_ns_ = now_ns;
  ++samples_;
  last_sample_ns_ = now_ns;
  recent_ns_.push_back(now_ns);
  while (!recent_ns_.empty() && recent_ns_.front() <= now_ns - kWindowNs) recent_ns_.pop_front();
}

void HealthTracker::set_counters(std::int64_t now_ns, std::uint64_t errors, std::uint64_t drops) {
  if (errors > errors_ || drops > drops_) last_error_ns_ = now_ns;
  errors_ = errors;
  drops_ = drops;
}

zeus::hal::DriverHealth HealthTracker::snapshot(std::int64_t now_ns) const {
  using zeus::hal::HealthStatus;
  zeus::hal::DriverHealth h;
  h.name = name_;
  h.expected_rate_hz = expected_rate_hz_;
  h.last_sample_ns = last_sample_ns_;
  h.samples = samples_;
  h.errors = errors_;
  h.drops = drops_;
  h.detail = detail_;
  std::size_t in_window = 0;
  for (const auto t : recent_ns_) {
    if (t > now_ns - kWindowNs) ++in_window;
  }
  h.measured_rate_hz = static_cast<double>(in_window);
  h.status = zeus::hal::status_from_age(now_ns, last_sample_ns_, expected_rate_hz_);
  if (h.status == HealthStatus::kOk) {
    const bool settled = now_ns - first_sample_ns_ >= kWindowNs;
    const bool slow = settled && h.measured_rate_hz < 0.8 * expected_rate_hz_;
    const bool fresh_errors = last_error_ns_ != 0 && now_ns - last_error_ns_ < kWindowNs;
    if (slow || fresh_errors) h.status = HealthStatus::kDegraded;
  }
  return h;
}

}  // namespace zeus::gnss
