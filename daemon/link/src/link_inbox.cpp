#include "link_inbox.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <utility>

#include "zeus/link/wire_codes.hpp"

namespace zeus::link {

LinkInbox::LinkInbox(AuthorityConfig authority, std::int64_t command_deadline_ns)
    : command_deadline_ns_(command_deadline_ns), authority_(authority) {}

bool LinkInbox::on_command(const Instant& now, const std::string& sender,
                           const dbc::Result<safety::Command>& adapted, std::uint64_t sequence,
                           std::int64_t sender_stamp_wall_ns) {
  std::lock_guard lock(mutex_);
  if (!adapted) {
    authority_.count_invalid(sender, adapted.error_message());
    events_.push(LinkEvent::Kind::kCommandRejected, sender, authority_.last_rejection(),
                 now.mono_ns);
    return false;
  }
  const CommandVerdict verdict = authority_.on_command(now, sender, sequence, sender_stamp_wall_ns);
  if (!verdict.accepted()) {
    events_.push(LinkEvent::Kind::kCommandRejected, sender, verdict.detail, now.mono_ns);
    return false;
  }
  pending_command_ = AuthorizedCommand{adapted.value(), sender, sender_stamp_wall_ns};
  pending_command_->command.lease = verdict.lease;
  deadline_watch_ = true;
  return true;
}

// Every sample costs at most a lookup before it is known to be a resend or over its sender's
// budget (RequestQueue): a flood cannot make the listener thread slow for anyone else.
LinkInbox::RequestOutcome LinkInbox::on_request(const Instant& now, const std::string& sender,
                                                const std::string& sender_name,
                                                std::uint64_t request_id, std::uint8_t kind_code,
                                                const std::string& subject) {
  using What = RequestOutcome::What;
  std::lock_guard lock(mutex_);
  const auto seen = requests_waiting_.lookup(sender, request_id, now.mono_ns);
  if (seen.seen == RequestQueue::Seen::kAnswered) return {What::kRepeat, seen.answer, {}, {}};
  if (seen.seen == RequestQueue::Seen::kPending || !requests_waiting_.admit(sender, now.mono_ns)) {
    return {};
  }
  ++requests_;
  RequestOutcome refused{What::kRefused, std::nullopt, {}, last_mode_};
  const auto type = request_from_wire(kind_code);
  if (!type) {
    refused.reason = fmt::format("unknown request kind {}", kind_code);
  } else {
    const RequestVerdict verdict =
        authority_.check_request(now, sender, sender_name, *type, subject);
    if (verdict.allowed) {
      if (requests_waiting_.offer(
              IncomingRequest{sender, sender_name, request_id, *type, now.mono_ns})) {
        return {What::kQueued, std::nullopt, {}, {}};
      }
      // Its sender has enough waiting: undo a reservation, drop it (a resend comes).
      authority_.finish_request(now, sender, sender_name, *type, false);
      return {What::kDropped, std::nullopt, {}, {}};
    }
    refused.reason = verdict.reason;
  }
  events_.push(LinkEvent::Kind::kRequestRejected, sender, refused.reason, now.mono_ns);
  return refused;
}

void LinkInbox::remember(const std::string& sender, std::uint64_t request_id, Answer answer,
                         std::int64_t now_mono_ns) {
  std::lock_guard lock(mutex_);
  requests_waiting_.remember(sender, request_id, std::move(answer), now_mono_ns);
}

void LinkInbox::on_decided(const Instant& now, const IncomingRequest& request, bool accepted,
                           safety::Mode mode_after) {
  std::lock_guard lock(mutex_);
  last_mode_ = mode_after;
  const bool had_lease = authority_.lease() && !authority_.lease()->provisional;
  events_.push_loss(authority_.finish_request(now, request.client_id, request.client_name,
                                              request.request, accepted),
                    now.mono_ns);
  const auto& lease = authority_.lease();
  if (!had_lease && lease && !lease->provisional && lease->holder == request.client_id) {
    events_.push(LinkEvent::Kind::kLeaseAcquired, request.client_id,
                 lease->holder_subject.empty()
                     ? request.client_name
                     : fmt::format("identity '{}' (calls itself '{}')", lease->holder_subject,
                                   request.client_name),
                 now.mono_ns);
  }
}

void LinkInbox::on_refused(const Instant& now, const IncomingRequest& request) {
  std::lock_guard lock(mutex_);
  authority_.finish_request(now, request.client_id, request.client_name, request.request, false);
}

void LinkInbox::on_heartbeat(const Instant& now, const std::string& sender) {
  std::lock_guard lock(mutex_);
  authority_.on_heartbeat(now, sender);
}

void LinkInbox::on_liveliness_lost(const Instant& now, const std::string& who, bool heartbeat,
                                   bool lease_expired) {
  std::lock_guard lock(mutex_);
  const bool holder = authority_.lease() && authority_.lease()->holder == who;
  const bool reported =
      std::find(recently_lost_.begin(), recently_lost_.end(), who) != recently_lost_.end();
  if ((heartbeat || holder) && !(reported && !who.empty())) {
    ++liveliness_lost_;
    events_.push(LinkEvent::Kind::kLivelinessLost, who,
                 lease_expired ? "lease expired" : "writer gone", now.mono_ns);
    recently_lost_.push_back(who);
    if (recently_lost_.size() > 64) recently_lost_.pop_front();
  }
  events_.push_loss(authority_.on_liveliness_lost(who), now.mono_ns);
}

bool LinkInbox::on_deadline_missed(const Instant& now) {
  std::lock_guard lock(mutex_);
  if (!deadline_watch_ || !authority_.lease()) return false;
  deadline_watch_ = false;
  ++deadline_missed_;
  events_.push(LinkEvent::Kind::kDeadlineMissed, authority_.lease()->holder,
               fmt::format("no command for {} ms", command_deadline_ns_ / 1'000'000), now.mono_ns);
  return true;
}

void LinkInbox::tick(const Instant& now) {
  std::lock_guard lock(mutex_);
  events_.push_loss(authority_.tick(now), now.mono_ns);
}

LinkInbox::Taken LinkInbox::take(std::size_t max_requests) {
  std::lock_guard lock(mutex_);
  Taken taken;
  taken.command = std::exchange(pending_command_, std::nullopt);
  taken.requests = requests_waiting_.take(max_requests);
  taken.lease = authority_.lease_in_force();
  return taken;
}

std::optional<AuthorizedCommand> LinkInbox::take_command() {
  std::lock_guard lock(mutex_);
  return std::exchange(pending_command_, std::nullopt);
}

std::vector<IncomingRequest> LinkInbox::take_requests(std::size_t max) {
  std::lock_guard lock(mutex_);
  return requests_waiting_.take(max);
}

std::vector<LinkEvent> LinkInbox::take_events() {
  std::lock_guard lock(mutex_);
  return events_.take();
}

LinkStatusView LinkInbox::status_view(safety::Mode mode) {
  std::lock_guard lock(mutex_);
  last_mode_ = mode;
  LinkStatusView view;
  view.counters = authority_.counters();
  view.liveliness_lost = liveliness_lost_;
  view.deadline_missed = deadline_missed_;
  if (const auto& lease = authority_.lease(); lease && !lease->provisional) {
    view.commander_id = lease->holder;
    view.commander_name = lease->holder_name;
    view.commander_subject = lease->holder_subject;
  }
  view.last_rejection = authority_.last_rejection();
  return view;
}

LinkStats LinkInbox::stats() const {
  std::lock_guard lock(mutex_);
  LinkStats stats;
  stats.authority = authority_.counters();
  stats.lease = authority_.lease();
  stats.last_rejection = authority_.last_rejection();
  stats.liveliness_lost = liveliness_lost_;
  stats.deadline_missed = deadline_missed_;
  stats.requests = requests_;
  stats.requests_dropped = requests_waiting_.dropped();
  stats.dropped_events = events_.dropped();
  return stats;
}

}  // namespace zeus::link
