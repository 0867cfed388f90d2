// What the link reports to zeusd, waiting for its next step: bounded (the oldest is dropped and
// counted), and a sender repeating itself (a flood of the same rejected request) is one event,
// counted. Not thread-safe: LinkInbox calls it under its lock.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "zeus/link/command_authority.hpp"
#include "zeus/link/daemon_link.hpp"

namespace zeus::link {

class LinkEventQueue {
 public:
  static constexpr std::size_t kMaxEvents = 1024;

  void push(LinkEvent::Kind kind, std::string participant_id, std::string detail,
            std::int64_t mono_ns);
  // A lease ended (CommandAuthority says why), if it did.
  void push_loss(const std::optional<LeaseLoss>& loss, std::int64_t mono_ns);
  std::vector<LinkEvent> take();
  std::uint64_t dropped() const { return dropped_; }

 private:
  std::deque<LinkEvent> events_;
  std::uint64_t dropped_ = 0;
};

}  // namespace zeus::link
