// One zeusctl session: one DDS participant (so one commander), the manual command, and the
// 50 Hz heartbeat that keeps that command fresh for zeusd while the session holds the lease.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "actions.hpp"
#include "zeus/client/client.hpp"

namespace zeus::zeusctl {

enum Exit : int { kOk = 0, kRefused = 1, kNoDaemon = 2, kUsage = 3, kInterrupted = 130 };

// Set from the signal handler; every wait in the session gives up when it is set.
extern std::atomic<bool> g_interrupted;

// The command a driver "holds" with hands and feet: what the heartbeat repeats.
struct ManualCommand {
  double steer_deg = 0.0;
  double accel_mps2 = 0.0;
  double brake_fraction = 0.5;        // held at first: engaging must not roll, shifting needs it
  std::optional<vehicle::Gear> gear;  // asked for until the vehicle reports it
};

class Session {
 public:
  explicit Session(const client::ClientConfig& config);
  ~Session();  // stops the heartbeat (call finish() first to disengage)
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  int run(const Action& action);
  // Leaving: disengages if this session engaged the car and it is still engaged.
  int finish();

 private:
  int connect();
  int request(client::Request kind);
  int arm();
  int engage();
  int stop_request(client::Request kind);
  int set(const Action& action);
  int gear(const Action& action);  // refused at once on a car that does not shift by wire
  int send_once(const std::string& what);
  int confirm(const std::string& what);
  int await_accepted(const std::string& what, const ManualCommand& m,
                     std::uint64_t rejections_before, std::uint64_t accepted_before,
                     std::int64_t after_ns);
  int wait_for_gear(vehicle::Gear gear);
  int hold(double seconds);
  int status();
  int watch(const Action& action);
  int tf(const Action& action);

  // Prints what the client library reported (another writer on zeusd's topics, a new
  // supervisor) since the last call, to stderr.
  void print_warnings();
  void start_stream();
  void stop_stream();
  void heartbeat_loop(const std::stop_token& stop);
  void send_locked(const ManualCommand& m);  // send_mutex_ held
  // Waits until the heartbeat sent the manual command as it is now; false if it stopped.
  bool wait_sent(std::chrono::milliseconds timeout);
  // A supervisor status received after `since` (wall ns), waiting at most `timeout`.
  std::optional<client::Status> status_after(std::int64_t since_ns,
                                             std::chrono::milliseconds timeout) const;
  std::optional<std::string> my_rejection(std::uint64_t before) const;
  std::uint64_t rejections() const;
  std::string describe(const ManualCommand& m) const;
  std::string supervisor() const;  // "GUID (how it was chosen)", "" while unbound
  bool still_engaged(std::string& why) const;

  client::Client client_;
  bool connected_ = false;
  bool engaged_ = false;  // this session's engage was accepted and not yet undone
  std::int64_t engaged_at_ns_ = 0;

  mutable std::mutex mutex_;  // manual_, streaming_, version counters
  std::condition_variable_any changed_;
  ManualCommand manual_;
  bool streaming_ = false;
  std::uint64_t version_ = 0;       // bumped on every change of manual_
  std::uint64_t sent_version_ = 0;  // version of the last command the heartbeat sent
  std::mutex send_mutex_;           // one writer at a time: sequence numbers stay ordered
  std::jthread heartbeat_;          // last: stopped first
};

}  // namespace zeus::zeusctl
