// The doubling back-off of everything that retries a failed device or connection: the first
// retry waits `first`, each next one twice the last, never more than `most`; a success starts
// again from `first`. (The threaded drivers' ReadingLoop waits a fixed reopen_backoff_ms.)
#pragma once

#include <algorithm>
#include <cstdint>

namespace zeus::hal {

class Backoff {
 public:
  constexpr Backoff(std::int64_t first_ns, std::int64_t most_ns)
      : first_ns_(first_ns), most_ns_(most_ns), next_ns_(first_ns) {}

  // The wait before this retry; the one after it doubles, up to `most`.
  constexpr std::int64_t next_ns() {
    const std::int64_t wait = next_ns_;
    next_ns_ = std::min(next_ns_ * 2, most_ns_);
    return wait;
  }
  // After a success.
  constexpr void reset() { next_ns_ = first_ns_; }

 private:
  std::int64_t first_ns_;
  std::int64_t most_ns_;
  std::int64_t next_ns_;
};

}  // namespace zeus::hal
