// What the bench sees of its run, for the live view, the summary and the plot: zeusd's status
// and the car's state over DDS (as an observer: it never arms), the simulated car's ground
// truth (zeus-sim's JSON lines, in the map's ENU frame, which is the route's), route progress,
// the judge's running verdict (asked of zeus-sim's control socket each poll), and the events
// worth marking (mode changes, faults, exits).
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

#include "zeus/bench/sim_control.hpp"
#include "zeus/sim_world/judge.hpp"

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

// The judge's counts in one line: lane-boundary crossings, stops (and the last one's distance to
// its stop line), stop signs and red lights run, collisions, pedestrians not yielded to, speeding.
std::string judge_counts(const sim_world::JudgeResult& judge);

class Observer {
 public:
  // `sim_control`: zeus-sim's control socket ("" = no judge to ask).
  Observer(const client::Route& route, std::filesystem::path truth,
           std::chrono::steady_clock::time_point truth_start,
           std::filesystem::path sim_control = {});
  // Joins the DDS domain (ZEUS_DDS_DOMAIN) as an observer bound to zeusd's stop socket;
  // `identity`: its DDS Security identity directory ("" = unsecured).
  void connect(const std::filesystem::path& stop_socket, const std::string& identity = "");
  // The judge's final verdict (zeus-sim's --judge-json, once it has stopped); false, keeping
  // the last running one, when it cannot be read (`problem` says why).
  bool read_final_judge(const std::filesystem::path& judge_json, std::string& problem);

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
  // The judge's verdict: running while zeus-sim runs, final after read_final_judge.
  const std::optional<sim_world::JudgeResult>& judge() const { return judge_; }
  bool judge_final() const { return judge_final_; }

 private:
  void read_truth();
  void ask_judge();
  const client::Route& route_;
  std::filesystem::path truth_path_;
  std::chrono::steady_clock::time_point truth_start_;
  std::uintmax_t truth_offset_ = 0;
  std::string truth_partial_;
  std::vector<TruthSample> trail_;
  double progress_m_ = 0, engaged_s_ = 0, observed_s_ = 0, max_speed_ = 0, distance_m_ = 0;
  double last_poll_s_ = -1;
  std::unique_ptr<client::Client> client_;
  std::unique_ptr<SimControl> sim_;
  std::optional<sim_world::JudgeResult> judge_;
  bool judge_final_ = false;
  mutable std::mutex mutex_;  // events_, faults_, mode_ (written from DDS callbacks)
  std::vector<Event> events_;
  std::set<std::string> faults_;
  std::optional<client::Mode> mode_;
};

}  // namespace zeus::bench
