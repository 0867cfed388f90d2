#include "link_event_queue.hpp"

#include <utility>

namespace zeus::link {

void LinkEventQueue::push(LinkEvent::Kind kind, std::string participant_id, std::string detail,
                          std::int64_t mono_ns) {
  if (kind != LinkEvent::Kind::kLeaseLost && !events_.empty() && events_.back().kind == kind &&
      events_.back().participant == participant_id && events_.back().detail == detail &&
      !events_.back().lease_end) {
    ++events_.back().repeats;
    events_.back().mono_ns = mono_ns;
    return;
  }
  if (events_.size() >= kMaxEvents) {
    events_.pop_front();
    ++dropped_;
  }
  events_.push_back(LinkEvent{kind, std::move(participant_id), std::move(detail), mono_ns, {}});
}

void LinkEventQueue::push_loss(const std::optional<LeaseLoss>& loss, std::int64_t mono_ns) {
  if (!loss) return;
  push(LinkEvent::Kind::kLeaseLost, loss->holder, to_string(loss->why), mono_ns);
  events_.back().lease_end = loss->why;
}

std::vector<LinkEvent> LinkEventQueue::take() {
  std::vector<LinkEvent> out(events_.begin(), events_.end());
  events_.clear();
  return out;
}

}  // namespace zeus::link
