#include "rx_checks.hpp"

#include <algorithm>

namespace zeus::safety::detail {

void check_rx_event(const Config& config, State& state, const RxEvent& event, TimeNs now_ns,
                    FaultSet& faults) {
  if (event.message >= config.rx.size()) {
    faults.set(Fault::kRxUnknown);
    ++state.counters.rx_unknown;
    return;
  }
  const RxMessage& msg = config.rx[event.message];
  RxTrack& track = state.rx[event.message];
  if (msg.has_checksum && !event.checksum_ok) {
    faults.set(Fault::kRxChecksum);
    ++state.counters.rx_checksum_errors;
    return;  // a corrupt frame proves nothing about the sender being alive
  }
  if (msg.counter_modulo != 0) {
    const bool in_range = event.counter < msg.counter_modulo;
    const bool next = !track.seen || event.counter == (track.last_counter + 1) % msg.counter_modulo;
    track.last_counter = event.counter;  // resynchronise on whatever arrived
    if (!in_range || !next) {
      faults.set(Fault::kRxCounter);
      ++state.counters.rx_counter_errors;
      return;  // a repeated counter is a stuck sender: it must not refresh the lag timer
    }
  }
  track.seen = true;
  track.last_ns = std::max(track.last_ns, std::min(event.stamp_ns, now_ns));
}

bool check_rx_lag(const Config& config, State& state, TimeNs now_ns, FaultSet& faults) {
  bool all_seen = true;
  for (std::size_t i = 0; i < config.rx.size(); ++i) {
    RxTrack& track = state.rx[i];
    if (!track.seen) {
      all_seen = false;
      continue;
    }
    const TimeNs max_age = config.rx[i].period_ns * config.limits.feedback_lag_periods;
    const bool lagging = now_ns - track.last_ns > max_age;
    if (lagging) {
      faults.set(Fault::kRxLag);
      if (!track.lagging) ++state.counters.rx_lag_errors;  // count onsets, not steps
    }
    track.lagging = lagging;
  }
  return all_seen;
}

}  // namespace zeus::safety::detail
