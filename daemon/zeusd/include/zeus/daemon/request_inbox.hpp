// The requests for the safety core that zeusd holds itself until a step takes them — its own
// stops (a shutdown, a lost commander) and the local stop socket's — and the answering of every
// request a step decided. Clients' DDS requests wait in the link (per sender, bounded, stops
// first) until a step has room for them. Not thread-safe: every call under the step mutex.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "zeus/daemon/local_stop_server.hpp"
#include "zeus/daemon/step_log.hpp"
#include "zeus/link/daemon_link.hpp"
#include "zeus/safety/core.hpp"

namespace zeus::daemon {

// A request for the core: from a client (reply goes back over DDS), from the local stop
// socket (answered there), or injected by zeusd itself (only logged).
struct PendingRequest {
  safety::Request request = safety::Request::kArm;
  std::optional<link::IncomingRequest> from_client;
  std::optional<LocalStopRequest> from_local;
  std::string why;  // who asked, for the log, when it is not a client
};

class RequestInbox {
 public:
  // zeusd's own requests wait at most this many at a time (each kind once): they are stops.
  static constexpr std::size_t kMaxInjected = 4;

  // `link`, `local_stop`: where answers go (null: that path is off).
  RequestInbox(link::DaemonLink* link, LocalStopServer* local_stop, StepLog& log);

  // zeusd's own stop request for the next step (each kind once: they are idempotent stops).
  void inject(safety::Request request, std::string why);
  // A request read from the local stop socket (at most LocalStopServer::kMaxConnections wait).
  void add_local(safety::Request request, LocalStopRequest from);
  // For the next step: zeusd's own first, then the local socket's, at most
  // safety::kMaxRequestsPerStep (the rest wait for the following step).
  std::vector<PendingRequest> take();

  // Answers each of the step's requests (`taken`, in the order given to the core) with the
  // core's reply, and logs it.
  void answer(const std::vector<PendingRequest>& taken, const safety::Outputs& outputs);

 private:
  link::DaemonLink* link_;
  LocalStopServer* local_stop_;
  StepLog& log_;
  std::vector<PendingRequest> injected_;
  std::vector<PendingRequest> local_;
};

}  // namespace zeus::daemon
