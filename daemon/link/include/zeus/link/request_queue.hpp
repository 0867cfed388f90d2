// Requests waiting for the safety core, and the answers given, kept per sender (participant
// GUID) so that no sender can delay or evict another's. Pure and I/O-free.
//
//  - Each sender may make `new_per_second` new requests a second (bursts of `burst`) and have
//    at most `pending_per_sender` waiting; beyond that its new requests are dropped unanswered
//    before anything else is done with them (a client resends the same id until answered, so
//    a legitimate one gets in a moment later; a flooder only loses its own requests, and costs
//    the daemon a lookup each).
//  - take() hands the core stop requests first, strongest first (estop, then disengage, then
//    disarm), each kind round robin over the senders, then the others the same way: a stop
//    never waits behind another request, and one sender's requests never crowd out another's.
//    (A sender's own stop may so overtake its own earlier arm: stopping first is the safe
//    reading of "arm, then estop" arriving in one step.)
//  - Each sender remembers its last `replies_per_sender` answers, so a resend (same id) is
//    answered from there instead of running again; only the sender's own new requests evict
//    them.
//  - At most `senders` senders are remembered; a new one evicts the one silent longest that
//    has nothing waiting. (Answers only matter while their client still resends, ~ its reply
//    timeout, so an evicted answer was long collected.)
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "zeus/link/command_authority.hpp"

namespace zeus::link {

// A request that passed the authority: queued here, then decided by the safety core, then
// answered (DaemonLink::reply).
struct IncomingRequest {
  std::string client_id;  // participant GUID
  std::string client_name;
  std::uint64_t request_id = 0;
  safety::Request request = safety::Request::kArm;
  std::int64_t received_mono_ns = 0;
};

// What a request was answered (repeated on resends).
struct Answer {
  std::uint8_t kind = 0;  // wire kind code (may be one the daemon does not know)
  bool accepted = false;
  std::string reason;
  safety::Mode mode = safety::Mode::kStandby;  // the supervisor's mode after it
};

// estop, disengage, disarm: they only take authority away from the car.
bool is_stop(safety::Request type);

class RequestQueue {
 public:
  struct Limits {
    std::size_t pending_per_sender = 4;
    std::size_t replies_per_sender = 32;
    std::size_t senders = 1024;
    double new_per_second = 50.0;  // zeusctl and the client library make a few per minute
    double burst = 16.0;
  };

  enum class Seen : std::uint8_t {
    kNew,       // never seen: decide it (authority, then offer() or remember())
    kPending,   // waiting for the core already: a resend, ignore it
    kAnswered,  // answered already: repeat *answer
  };
  struct Lookup {
    Seen seen = Seen::kNew;
    std::optional<Answer> answer;
  };

  RequestQueue() : RequestQueue(Limits{}) {}
  explicit RequestQueue(Limits limits);

  Lookup lookup(const std::string& sender, std::uint64_t request_id, std::int64_t now_ns);
  // A new request from `sender` at now_ns: within its rate? False = drop it (counted).
  bool admit(const std::string& sender, std::int64_t now_ns);
  // Queues a new request for the core; false (dropped, counted) when its sender has
  // pending_per_sender waiting already or no sender slot is free.
  bool offer(IncomingRequest request);
  // Up to `max` requests for the next step, in the order above.
  std::vector<IncomingRequest> take(std::size_t max);
  // Remembers the answer to (sender, id): decided by the core, or refused before it.
  void remember(const std::string& sender, std::uint64_t request_id, Answer answer,
                std::int64_t now_ns);

  std::size_t pending() const;
  bool stop_pending() const;
  std::uint64_t dropped() const { return dropped_; }
  std::size_t senders() const { return senders_.size(); }

 private:
  struct Sender {
    std::deque<IncomingRequest> waiting;      // arrival order
    std::map<std::uint64_t, Answer> answers;  // by request id
    std::deque<std::uint64_t> answer_order;   // oldest first
    std::int64_t last_seen_ns = 0;
    double tokens = -1.0;  // rate limit; < 0 = not started (a full burst)
    std::int64_t refilled_ns = 0;
  };
  Sender* sender_slot(const std::string& id, std::int64_t now_ns);

  Limits limits_;
  std::map<std::string, Sender> senders_;
  std::string next_start_;  // round robin: the sender served first in the next take()
  std::uint64_t dropped_ = 0;
};

}  // namespace zeus::link
