// zeusd's side of the local stop socket (protocol: zeus/interface/local_stop.hpp). Passive:
// zeusd's epoll loop watches fd() and every connection fd this hands out, and calls back in;
// nothing here blocks (all sockets are non-blocking). Not thread-safe: every call under the
// step mutex. Only the loop's thread may un-watch fds, so answer() (which a step on a DDS
// thread may call) only sends and shuts the connection down; the loop closes it (reap(), or
// read() on its EOF).
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "zeus/daemon/event_loop.hpp"
#include "zeus/interface/local_stop.hpp"

namespace zeus::daemon {

// Who connected (SO_PEERCRED), for the log.
struct LocalPeer {
  pid_t pid = 0;
  uid_t uid = 0;
  gid_t gid = 0;
};

struct LocalStopRequest {
  std::uint64_t connection = 0;  // answer() it by this
  LocalPeer peer;
  interface::LocalVerb verb = interface::LocalVerb::kEstop;
};

class LocalStopServer {
 public:
  static constexpr std::size_t kMaxConnections = 8;
  static constexpr std::size_t kMaxLine = 64;

  // Binds `path` (mode 0660; its directory is created if missing). A stale socket file (nobody
  // accepts on it) is replaced; a live one, or anything that is not a socket, is an error.
  // `unwatch(fd)` is called before a connection fd is closed (remove it from the loop).
  // Throws hal::ConfigError with the sentence to show.
  LocalStopServer(std::filesystem::path path, std::function<void(int)> unwatch);
  ~LocalStopServer();  // closes everything, removes the socket file
  LocalStopServer(const LocalStopServer&) = delete;
  LocalStopServer& operator=(const LocalStopServer&) = delete;

  int fd() const { return listen_.get(); }
  const std::filesystem::path& path() const { return path_; }

  // The listening socket is readable: accepts what waits; returns the new connections' fds.
  std::vector<int> accept_connections();
  // A connection is readable: a complete request line gives a request; a bad or oversized one
  // is answered with an error and closed; EOF closes it.
  std::optional<LocalStopRequest> read(int fd);
  // Sends `line` on the connection (if it is still open) and shuts it down.
  void answer(std::uint64_t connection, const std::string& line);
  // Closes what was answered (the loop's thread).
  void reap();

 private:
  struct Connection {
    UniqueFd fd;
    std::uint64_t id = 0;
    LocalPeer peer;
    std::string buffer;
    bool asked = false;     // a request was read: waits for answer()
    bool answered = false;  // shut down: reap() closes it
  };
  void close_connection(int fd);

  std::filesystem::path path_;
  std::function<void(int)> unwatch_;
  UniqueFd listen_;
  std::map<int, Connection> connections_;
  std::uint64_t next_id_ = 1;
};

}  // namespace zeus::daemon
