// The link's request handling, without DDS: every command, request, heartbeat and liveliness
// change judged by the command authority, what survives waiting for zeusd's next step (the
// newest command; requests per sender in the RequestQueue), the events for zeusd's log, and the
// link's counters. Thread-safe (one mutex): Cyclone's listener threads and zeusd's control step
// call it. Answers are not sent from here: the caller writes them (LinkEndpoints).
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "link_event_queue.hpp"
#include "zeus/hal/priority_mutex.hpp"
#include "zeus/link/command_adapter.hpp"
#include "zeus/link/command_authority.hpp"
#include "zeus/link/daemon_link.hpp"
#include "zeus/link/request_queue.hpp"

namespace zeus::link {

// What the supervisor status carries from the link itself.
struct LinkStatusView {
  AuthorityCounters counters;
  std::uint64_t liveliness_lost = 0;
  std::uint64_t deadline_missed = 0;
  std::string commander_id;  // the confirmed lease holder ("" = none)
  std::string commander_name;
  std::string commander_subject;  // authenticated name on a secured link
  std::string last_rejection;
};

class LinkInbox {
 public:
  LinkInbox(AuthorityConfig authority, std::int64_t command_deadline_ns);

  // A command from `sender`, converted for the core (or why it could not be). True when
  // accepted: it is the newest waiting now.
  bool on_command(const Instant& now, const std::string& sender,
                  const dbc::Result<safety::Command>& adapted, std::uint64_t sequence,
                  std::int64_t sender_stamp_wall_ns);

  struct RequestOutcome {
    enum class What : std::uint8_t {
      kRepeat,   // answered before: send `answer` again
      kIgnored,  // a resend of one still waiting, or over its sender's rate: nothing to do
      kQueued,   // waiting for the core
      kDropped,  // its sender has enough waiting: dropped unanswered (a resend comes)
      kRefused,  // refused before the core: answer it with `reason`, `mode`
    };
    What what = What::kIgnored;
    std::optional<Answer> answer;
    std::string reason;
    safety::Mode mode = safety::Mode::kStandby;  // the mode zeusd last reported
  };
  // A request from `sender` of the wire kind `kind_code` (refused if it is no request).
  // `subject`: the sender's authenticated name on a secured link ("" otherwise).
  RequestOutcome on_request(const Instant& now, const std::string& sender,
                            const std::string& sender_name, std::uint64_t request_id,
                            std::uint8_t kind_code, const std::string& subject = {});
  // The answer given to (sender, id), repeated on its resends.
  void remember(const std::string& sender, std::uint64_t request_id, Answer answer,
                std::int64_t now_mono_ns);
  // The safety core decided `request` (settles a reserved lease), or zeusd refused it itself.
  void on_decided(const Instant& now, const IncomingRequest& request, bool accepted,
                  safety::Mode mode_after);
  void on_refused(const Instant& now, const IncomingRequest& request);

  void on_heartbeat(const Instant& now, const std::string& sender);
  // A command or heartbeat writer of `who` is no longer alive (`lease_expired`: its DDS lease
  // ran out, else the writer is gone). A client's two writers go together: reported once.
  void on_liveliness_lost(const Instant& now, const std::string& who, bool heartbeat,
                          bool lease_expired);
  // The command stream paused past its deadline; true when that is news (once per pause, and
  // only while someone holds the lease).
  bool on_deadline_missed(const Instant& now);
  void tick(const Instant& now);  // expires a silent lease

  struct Taken {
    std::optional<AuthorizedCommand> command;
    std::vector<IncomingRequest> requests;
    std::uint64_t lease = 0;
  };
  Taken take(std::size_t max_requests);
  std::optional<AuthorizedCommand> take_command();
  std::vector<IncomingRequest> take_requests(std::size_t max);
  std::vector<LinkEvent> take_events();

  // For the status topic; `mode` is the mode zeusd reports now (remembered for refusals).
  LinkStatusView status_view(safety::Mode mode);
  LinkStats stats() const;

 private:
  const std::int64_t command_deadline_ns_;
  mutable hal::PriorityMutex mutex_;
  CommandAuthority authority_;
  std::optional<AuthorizedCommand> pending_command_;
  RequestQueue requests_waiting_;  // per sender, bounded; answers kept per sender for resends
  LinkEventQueue events_;
  safety::Mode last_mode_ = safety::Mode::kStandby;
  std::deque<std::string> recently_lost_;  // participants whose liveliness loss was reported
  bool deadline_watch_ = false;            // a command arrived since the last deadline miss
  std::uint64_t liveliness_lost_ = 0;
  std::uint64_t deadline_missed_ = 0;
  std::uint64_t requests_ = 0;
};

}  // namespace zeus::link
