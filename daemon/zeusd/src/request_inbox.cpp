#include "zeus/daemon/request_inbox.hpp"

#include <utility>

#include "zeus/interface/local_stop.hpp"
#include "zeus/interface/text.hpp"

namespace zeus::daemon {

RequestInbox::RequestInbox(link::DaemonLink* link, LocalStopServer* local_stop, StepLog& log)
    : link_(link), local_stop_(local_stop), log_(log) {}

void RequestInbox::inject(safety::Request request, std::string why) {
  for (const auto& i : injected_) {
    if (i.request == request) return;
  }
  if (injected_.size() < kMaxInjected) {
    injected_.push_back({request, std::nullopt, std::nullopt, std::move(why)});
  }
}

void RequestInbox::add_local(safety::Request request, LocalStopRequest from) {
  local_.push_back({request, std::nullopt, from, "local operator"});
}

std::vector<PendingRequest> RequestInbox::take() {
  std::vector<PendingRequest> taken = std::exchange(injected_, {});
  while (!local_.empty() && taken.size() < safety::kMaxRequestsPerStep) {
    taken.push_back(std::move(local_.front()));
    local_.erase(local_.begin());
  }
  return taken;
}

void RequestInbox::answer(const std::vector<PendingRequest>& taken,
                          const safety::Outputs& outputs) {
  for (std::size_t i = 0; i < taken.size() && i < outputs.replies.size(); ++i) {
    const auto& reply = outputs.replies[i];
    const auto& pending = taken[i];
    // A client's name is what it chose to send: escaped, never a line of its own.
    const std::string who = interface::printable(
        pending.from_client ? pending.from_client->client_name : pending.why, 64);
    if (pending.from_local && local_stop_) {
      local_stop_->answer(
          pending.from_local->connection,
          interface::local_reply_line(reply.accepted, safety::to_string(reply.mode_after),
                                      safety::to_string(reply.reason)));
    }
    if (reply.accepted) {
      log_.info("request_accepted request={} from=\"{}\" mode={}", safety::to_string(reply.request),
                who, safety::to_string(reply.mode_after));
    } else {
      log_.warn("request_refused request={} from=\"{}\" reason=\"{}\" mode={}",
                safety::to_string(reply.request), who, safety::to_string(reply.reason),
                safety::to_string(reply.mode_after));
    }
    if (pending.from_client && link_) link_->reply(*pending.from_client, reply);
  }
}

}  // namespace zeus::daemon
