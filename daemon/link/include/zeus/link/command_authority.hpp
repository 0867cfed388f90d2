// Command authority: who may drive, and which of their commands are fresh.
//
// Pure and I/O-free (time is passed in), so every rule is unit-tested with a fake clock:
//  - at most one commander (a DDS participant GUID) holds the lease, recorded with its
//    authenticated name on a secured link (from its certificate, checked by DDS Security);
//    `arm`/`engage` acquire it when free; commands and arm/engage/reset from anyone else are
//    rejected and counted;
//  - each lease acquired gets the next generation number; the commands accepted under it
//    carry it (safety::Command::lease), so the core never counts one lease's command for
//    another (a client engaging on the previous commander's last command);
//  - stop-type requests (disarm, disengage, estop) are allowed from anyone: they only ever take
//    authority away from the car, and a safety operator must always be able to stop it;
//  - reset needs the lease: over DDS only the commander may clear a latched fault (with no
//    lease, nobody may; the operator on zeusd's host uses the local socket instead);
//  - sequence numbers must strictly increase within a lease (equal or lower = replayed); a new
//    lease starts a new history, so a commander that sent UINT64_MAX is not locked out forever;
//  - a command stamped more than max_command_age_ns ago (sender's wall clock against ours) is
//    stale; one stamped more than max_future_ns ahead is rejected too (clock skew or forgery);
//  - the lease is lost when the holder's DDS liveliness is lost, when it disarms, or when
//    nothing (command, heartbeat, request) came from it for lease_timeout_ns.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "zeus/safety/command.hpp"

namespace zeus::link {

// Both clocks, read once by the caller: monotonic for timeouts, wall for comparing stamps that
// were made on another host.
struct Instant {
  std::int64_t mono_ns = 0;
  std::int64_t wall_ns = 0;
};

struct AuthorityConfig {
  std::int64_t max_command_age_ns = 100'000'000;
  std::int64_t max_future_ns = 20'000'000;
  std::int64_t lease_timeout_ns = 500'000'000;
};

enum class Rejection : std::uint8_t {
  kNone,
  kNotCommander,  // another participant holds the lease, or nobody does
  kStale,         // stamp older than max_command_age_ns
  kFuture,        // stamp ahead of our clock by more than max_future_ns
  kReplayed,      // sequence number not above the last accepted one
  kInvalid,       // malformed (NaN, unknown mode/gear, ...), reported by the caller
};
const char* to_string(Rejection rejection);

struct Lease {
  std::string holder;            // participant GUID
  std::string holder_name;       // what the client calls itself (display only, not trusted)
  std::string holder_subject;    // its authenticated identity name ("" = unsecured link)
  std::uint64_t generation = 0;  // 1, 2, ...: one more for every lease acquired
  std::optional<std::uint64_t> last_sequence;  // highest accepted within this lease
  std::int64_t acquired_mono_ns = 0;
  std::int64_t last_seen_mono_ns = 0;
  std::int64_t last_command_mono_ns = -1;  // -1 = no command yet
  // Reserved by an arm/engage the safety core has not answered yet; confirmed or dropped by
  // finish_request(). Reserving at once settles a race between two clients arming together.
  bool provisional = false;
};

struct AuthorityCounters {
  std::uint64_t accepted = 0;
  std::uint64_t not_commander = 0;
  std::uint64_t stale = 0;
  std::uint64_t future = 0;
  std::uint64_t replayed = 0;
  std::uint64_t invalid = 0;
  std::uint64_t liveliness_lost = 0;  // holder's liveliness lost (lease dropped)
  std::uint64_t lease_timeouts = 0;   // holder silent for lease_timeout_ns
  std::uint64_t rejected() const { return not_commander + stale + future + replayed + invalid; }
};

struct CommandVerdict {
  Rejection rejection = Rejection::kNone;
  std::string detail;       // the sentence reported (status, logs), empty when accepted
  std::uint64_t lease = 0;  // generation of the lease it was accepted under (0 = rejected)
  bool accepted() const { return rejection == Rejection::kNone; }
};

struct RequestVerdict {
  bool allowed = false;
  bool acquires_lease = false;  // the lease is reserved now, kept if the safety core accepts
  std::string reason;           // why not, when !allowed
};

enum class LeaseEnd : std::uint8_t { kReleased, kLivelinessLost, kTimeout };
const char* to_string(LeaseEnd end);

struct LeaseLoss {
  std::string holder;
  LeaseEnd why = LeaseEnd::kReleased;
};

class CommandAuthority {
 public:
  explicit CommandAuthority(AuthorityConfig config = {});

  // A command from `sender` with its own sequence number and wall-clock stamp.
  CommandVerdict on_command(const Instant& now, std::string_view sender, std::uint64_t sequence,
                            std::int64_t stamp_wall_ns);
  // The caller found the command malformed before asking (counted like other rejections).
  void count_invalid(std::string_view sender, std::string_view detail);

  // Step 1 of a request: may `sender` make it? Step 2, after the safety core decided:
  // finish_request() confirms or drops a reserved lease, or releases it on disarm.
  // `subject`: the sender's authenticated name on a secured link, recorded with a new lease.
  RequestVerdict check_request(const Instant& now, std::string_view sender,
                               std::string_view sender_name, safety::Request type,
                               std::string_view subject = {});
  std::optional<LeaseLoss> finish_request(const Instant& now, std::string_view sender,
                                          std::string_view sender_name, safety::Request type,
                                          bool safety_accepted);

  void on_heartbeat(const Instant& now, std::string_view sender);
  // Returns the loss if `participant` held the lease.
  std::optional<LeaseLoss> on_liveliness_lost(std::string_view participant);
  // Expires a silent lease.
  std::optional<LeaseLoss> tick(const Instant& now);

  const std::optional<Lease>& lease() const { return lease_; }
  // The generation of the lease in force (reserved or confirmed), 0 = none: Inputs::lease.
  std::uint64_t lease_in_force() const { return lease_ ? lease_->generation : 0; }
  const AuthorityCounters& counters() const { return counters_; }
  const std::string& last_rejection() const { return last_rejection_; }
  const AuthorityConfig& config() const { return config_; }

 private:
  CommandVerdict reject(Rejection why, std::string detail);
  // The holder as messages name it: its authenticated identity if any, else its own name.
  std::string holder_label() const;
  bool holds(std::string_view sender) const { return lease_ && lease_->holder == sender; }

  AuthorityConfig config_;
  std::optional<Lease> lease_;
  std::uint64_t generations_ = 0;  // leases acquired so far
  AuthorityCounters counters_;
  std::string last_rejection_;
};

}  // namespace zeus::link
