#include "zeus/link/command_authority.hpp"

#include <fmt/format.h>

namespace zeus::link {

namespace {

// Full GUIDs: participants of one process share most of the prefix, so a shortened id could
// name the wrong one (zeusctl finds its own rejections by "from <its GUID>").
std::string short_id(std::string_view guid) {
  return std::string(guid);
}
}  // namespace

const char* to_string(Rejection rejection) {
  switch (rejection) {
    case Rejection::kNone:
      return "accepted";
    case Rejection::kNotCommander:
      return "not the commander";
    case Rejection::kStale:
      return "stale";
    case Rejection::kFuture:
      return "stamped in the future";
    case Rejection::kReplayed:
      return "replayed";
    case Rejection::kInvalid:
      return "invalid";
  }
  return "?";
}

const char* to_string(LeaseEnd end) {
  switch (end) {
    case LeaseEnd::kReleased:
      return "released";
    case LeaseEnd::kLivelinessLost:
      return "liveliness lost";
    case LeaseEnd::kTimeout:
      return "timed out";
  }
  return "?";
}

CommandAuthority::CommandAuthority(AuthorityConfig config) : config_(config) {}

std::string CommandAuthority::holder_label() const {
  if (!lease_) return {};
  if (lease_->holder_subject.empty()) return lease_->holder_name;
  return fmt::format("identity '{}'", lease_->holder_subject);
}

CommandVerdict CommandAuthority::reject(Rejection why, std::string detail) {
  switch (why) {
    case Rejection::kNotCommander:
      ++counters_.not_commander;
      break;
    case Rejection::kStale:
      ++counters_.stale;
      break;
    case Rejection::kFuture:
      ++counters_.future;
      break;
    case Rejection::kReplayed:
      ++counters_.replayed;
      break;
    case Rejection::kInvalid:
      ++counters_.invalid;
      break;
    case Rejection::kNone:
      break;
  }
  last_rejection_ = detail;
  return CommandVerdict{why, std::move(detail)};
}

CommandVerdict CommandAuthority::on_command(const Instant& now, std::string_view sender,
                                            std::uint64_t sequence, std::int64_t stamp_wall_ns) {
  if (!holds(sender)) {
    return reject(Rejection::kNotCommander,
                  lease_ ? fmt::format("command #{} from {}: {} ({}) holds the lease", sequence,
                                       short_id(sender), holder_label(), short_id(lease_->holder))
                         : fmt::format("command #{} from {}: nobody holds the lease (arm first)",
                                       sequence, short_id(sender)));
  }
  const std::int64_t age_ns = now.wall_ns - stamp_wall_ns;
  if (age_ns > config_.max_command_age_ns) {
    return reject(Rejection::kStale,
                  fmt::format("command #{} from {}: {:.1f} ms old, limit {:.1f} ms", sequence,
                              short_id(sender), static_cast<double>(age_ns) / 1e6,
                              static_cast<double>(config_.max_command_age_ns) / 1e6));
  }
  if (-age_ns > config_.max_future_ns) {
    return reject(
        Rejection::kFuture,
        fmt::format("command #{} from {}: stamped {:.1f} ms ahead of this host, limit {:.1f} ms",
                    sequence, short_id(sender), static_cast<double>(-age_ns) / 1e6,
                    static_cast<double>(config_.max_future_ns) / 1e6));
  }
  if (lease_->last_sequence && sequence <= *lease_->last_sequence) {
    return reject(Rejection::kReplayed,
                  fmt::format("command #{} from {}: sequence not above the last accepted #{}",
                              sequence, short_id(sender), *lease_->last_sequence));
  }
  lease_->last_sequence = sequence;
  lease_->last_seen_mono_ns = now.mono_ns;
  lease_->last_command_mono_ns = now.mono_ns;
  ++counters_.accepted;
  return CommandVerdict{Rejection::kNone, {}, lease_->generation};
}

void CommandAuthority::count_invalid(std::string_view sender, std::string_view detail) {
  reject(Rejection::kInvalid, fmt::format("command from {}: {}", short_id(sender), detail));
}

RequestVerdict CommandAuthority::check_request(const Instant& now, std::string_view sender,
                                               std::string_view sender_name, safety::Request type,
                                               std::string_view subject) {
  const bool stop_type = type == safety::Request::kDisarm || type == safety::Request::kDisengage ||
                         type == safety::Request::kEstop;
  if (holds(sender)) {
    lease_->last_seen_mono_ns = now.mono_ns;
    return {true, false, {}};
  }
  if (stop_type) return {true, false, {}};
  if (type == safety::Request::kReset && !lease_) {
    ++counters_.not_commander;
    last_rejection_ = fmt::format("reset from {}: nobody holds the lease", short_id(sender));
    return {false, false,
            "reset needs the commander's lease (nobody holds it); on zeusd's host: "
            "zeusctl reset --local"};
  }
  if (lease_) {
    ++counters_.not_commander;
    last_rejection_ = fmt::format("request from {}: {} ({}) holds the lease", short_id(sender),
                                  holder_label(), short_id(lease_->holder));
    return {false, false, fmt::format("{} holds the lease", holder_label())};
  }
  // Free lease: arm/engage reserve it, as a new generation.
  lease_ = Lease{std::string(sender),
                 std::string(sender_name),
                 std::string(subject),
                 ++generations_,
                 std::nullopt,
                 now.mono_ns,
                 now.mono_ns,
                 -1,
                 true};
  return {true, true, {}};
}

std::optional<LeaseLoss> CommandAuthority::finish_request(const Instant& now,
                                                          std::string_view sender,
                                                          std::string_view sender_name,
                                                          safety::Request type,
                                                          bool safety_accepted) {
  if (!holds(sender)) return std::nullopt;
  lease_->last_seen_mono_ns = now.mono_ns;
  if (!sender_name.empty()) lease_->holder_name = std::string(sender_name);
  if (lease_->provisional) {
    // Refused by the safety core: the reservation never was a lease, nothing was lost.
    if (!safety_accepted) {
      lease_.reset();
      return std::nullopt;
    }
    lease_->provisional = false;
    return std::nullopt;
  }
  if (safety_accepted && type == safety::Request::kDisarm) {
    LeaseLoss loss{lease_->holder, LeaseEnd::kReleased};
    lease_.reset();
    return loss;
  }
  return std::nullopt;
}

void CommandAuthority::on_heartbeat(const Instant& now, std::string_view sender) {
  if (holds(sender)) lease_->last_seen_mono_ns = now.mono_ns;
}

std::optional<LeaseLoss> CommandAuthority::on_liveliness_lost(std::string_view participant) {
  if (!holds(participant)) return std::nullopt;
  ++counters_.liveliness_lost;
  LeaseLoss loss{lease_->holder, LeaseEnd::kLivelinessLost};
  lease_.reset();
  return loss;
}

std::optional<LeaseLoss> CommandAuthority::tick(const Instant& now) {
  if (!lease_ || now.mono_ns - lease_->last_seen_mono_ns <= config_.lease_timeout_ns) {
    return std::nullopt;
  }
  ++counters_.lease_timeouts;
  LeaseLoss loss{lease_->holder, LeaseEnd::kTimeout};
  lease_.reset();
  return loss;
}

}  // namespace zeus::link
