// What the bench sees of its run, for the live view, the summary and the plot: zeusd's status
// and the car's state over DDS (as an observer: it never arms), the simulated car's ground
// truth (JSON lines from the simulator, placed in the route's ENU frame at the route's start
// pose), route progress, and the events worth marking (mode changes, faults, exits).
#pragma once

#include <chrono>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>
#include <zeus/client/client.hpp>
#include <zeus/client/route.hpp>

namespace zeus::bench {

struct TruthSample {
  double t_s = 0;                // since the simulated car started
  double x = 0, y = 0, yaw = 0;  // route ENU
  double speed_mps = 0;
  bool engaged = false;  // zeusd's mode when the sample was read
};

struct Event {
  double t_s = 0;    // on the truth clock
  std::string kind;  // "ENGAGED", "SAFE_STOP", "FAULT", "STANDBY", "ARMED", "exit"
  std::string text;
};

class Observer {
 public:
  Observer(const client::Route& route, std::filesystem::path truth,
           std::chrono::steady_clock::time_point truth_start);
  // Joins the DDS domain (ZEUS_DDS_DOMAIN) as an observer bound to zeusd's stop socket.
  void connect(const std::filesystem::path& stop_socket);

  // Reads new truth lines and the latest status; called about once a second.
  void poll();
  void note(const std::string& kind, const std::string& text);  // an event now

  std::string view_block() const;   // the live view (several lines)
  std::string status_line() const;  // one line (headless)

  const std::vector<TruthSample>& trail() const { return trail_; }
  std::vector<Event> events() const;
  double progress_m() const { return progress_m_; }
  double engaged_s() const { return engaged_s_; }
  double observed_s() const { return observed_s_; }
  double max_speed_mps() const { return max_speed_; }
  double distance_m() const { return distance_m_; }
  std::set<std::string> faults() const;
  std::optional<client::Status> status() const;
  std::optional<client::VehicleState> vehicle() const;
  const client::Route& route() const { return route_; }
  double truth_now_s() const;

 private:
  void read_truth();
  const client::Route& route_;
  std::filesystem::path truth_path_;
  std::chrono::steady_clock::time_point truth_start_;
  std::uintmax_t truth_offset_ = 0;
  std::string truth_partial_;
  std::vector<TruthSample> trail_;
  double progress_m_ = 0, engaged_s_ = 0, observed_s_ = 0, max_speed_ = 0, distance_m_ = 0;
  double last_poll_s_ = -1;
  std::unique_ptr<client::Client> client_;
  mutable std::mutex mutex_;  // events_, faults_, mode_ (written from DDS callbacks)
  std::vector<Event> events_;
  std::set<std::string> faults_;
  std::optional<client::Mode> mode_;
};

}  // namespace zeus::bench
