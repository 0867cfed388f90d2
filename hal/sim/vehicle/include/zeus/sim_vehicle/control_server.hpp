// The simulators' JSON-line control channel: a listening UNIX stream socket; each client sends
// one JSON request per line and gets one line back per request. Non-blocking, driven by the
// owner's poll loop.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace zeus::sim_vehicle {

struct ControlClient {
  int fd = -1;
  std::string buffer;
};

class ControlServer {
 public:
  // Throws std::runtime_error naming the path when it cannot listen there.
  explicit ControlServer(const std::string& path);
  ~ControlServer();
  ControlServer(const ControlServer&) = delete;
  ControlServer& operator=(const ControlServer&) = delete;

  int fd() const { return fd_; }
  std::vector<ControlClient>& clients() { return clients_; }
  void accept_clients();
  // Accepts, reads every client, answers each complete line with handle(line) and drops
  // clients that went away.
  void serve(const std::function<std::string(const std::string& line)>& handle);

 private:
  std::string path_;
  int fd_ = -1;
  std::vector<ControlClient> clients_;
};

// Reads what is available into buffer; false on EOF/error.
bool read_available(int fd, std::string& buffer);
// Writes all of text (waiting while the peer's buffer is full); gives up if the peer is gone.
void write_all(int fd, const std::string& text);
// Splits buffered input into lines and answers each non-blank one on reply_fd.
void answer_lines(std::string& buffer, int reply_fd,
                  const std::function<std::string(const std::string& line)>& handle);

}  // namespace zeus::sim_vehicle
