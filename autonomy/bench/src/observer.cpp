#include "zeus/bench/observer.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

namespace zeus::bench {

Observer::Observer(const client::Route& route, std::filesystem::path truth,
                   std::chrono::steady_clock::time_point truth_start,
                   std::filesystem::path sim_control)
    : route_(route), truth_path_(std::move(truth)), truth_start_(truth_start) {
  if (!sim_control.empty()) sim_ = std::make_unique<SimControl>(std::move(sim_control));
}

void Observer::connect(const std::filesystem::path& stop_socket, const std::string& identity) {
  client::ClientConfig config{.name = "bench-view"};
  config.supervisor_socket = stop_socket.string();
  config.dds.identity = identity;
  client_ = std::make_unique<client::Client>(config);
  client_->on_status([this](const client::Status& s) {
    std::lock_guard lock(mutex_);
    for (const auto& f : s.faults) {
      if (faults_.insert(f).second) {
        events_.push_back({truth_now_s(), "fault", f});
      }
    }
    if (!mode_ || *mode_ != s.mode) {
      events_.push_back(
          {truth_now_s(), safety::to_string(s.mode), s.faults.empty() ? "" : s.faults.front()});
      mode_ = s.mode;
    }
  });
}

double Observer::truth_now_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - truth_start_).count();
}

void Observer::note(const std::string& kind, const std::string& text) {
  std::lock_guard lock(mutex_);
  events_.push_back({truth_now_s(), kind, text});
}

std::vector<Event> Observer::events() const {
  std::lock_guard lock(mutex_);
  return events_;
}

std::set<std::string> Observer::faults() const {
  std::lock_guard lock(mutex_);
  return faults_;
}

std::optional<client::Status> Observer::status() const {
  return client_ ? client_->status() : std::nullopt;
}

std::optional<client::VehicleState> Observer::vehicle() const {
  return client_ ? client_->vehicle_state() : std::nullopt;
}

void Observer::read_truth() {
  std::ifstream in(truth_path_, std::ios::binary);
  if (!in) return;
  in.seekg(static_cast<std::streamoff>(truth_offset_));
  std::string chunk((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  truth_offset_ += chunk.size();
  truth_partial_ += chunk;
  bool engaged = false;
  if (const auto st = status()) engaged = st->mode == client::Mode::kEngaged;
  for (auto nl = truth_partial_.find('\n'); nl != std::string::npos;
       nl = truth_partial_.find('\n')) {
    const std::string line = truth_partial_.substr(0, nl);
    truth_partial_.erase(0, nl + 1);
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.contains("x_m")) continue;
    // zeus-sim's car is in the map's ENU frame, which is the route's (same origin).
    TruthSample sample{j.value("t_s", 0.0),     j.value("x_m", 0.0),       j.value("y_m", 0.0),
                       j.value("yaw_rad", 0.0), j.value("speed_mps", 0.0), engaged};
    if (!trail_.empty())
      distance_m_ += std::hypot(sample.x - trail_.back().x, sample.y - trail_.back().y);
    max_speed_ = std::max(max_speed_, std::abs(sample.speed_mps));
    const auto place = route_.locate({sample.x, sample.y}, std::max(0.0, progress_m_ - 5.0));
    if (std::abs(place.offset_m) < 5.0) progress_m_ = std::max(progress_m_, place.along_m);
    trail_.push_back(sample);
  }
}

void Observer::ask_judge() {
  if (!sim_ || judge_final_) return;
  // Bounded: a simulator busy for longer is asked again on the next poll.
  const auto reply = sim_->request({{"cmd", "judge"}}, std::chrono::milliseconds(300));
  if (!reply || !reply->value("ok", false) || !reply->contains("judge")) return;
  auto result = sim_world::judge_from_json(reply->at("judge").dump());
  if (result) judge_ = std::move(result).value();
}

bool Observer::read_final_judge(const std::filesystem::path& judge_json, std::string& problem) {
  std::ifstream in(judge_json);
  if (!in) {
    problem = fmt::format("zeus-sim left no final verdict in {}", judge_json.string());
    return false;
  }
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto result = sim_world::judge_from_json(text);
  if (!result) {
    problem = fmt::format("{}: {}", judge_json.string(), result.error_message());
    return false;
  }
  judge_ = std::move(result).value();
  judge_final_ = true;
  return true;
}

void Observer::poll() {
  read_truth();
  ask_judge();
  const double now = truth_now_s();
  if (last_poll_s_ >= 0) {
    const double dt = now - last_poll_s_;
    observed_s_ += dt;
    if (const auto st = status(); st && st->mode == client::Mode::kEngaged) engaged_s_ += dt;
  }
  last_poll_s_ = now;
}

namespace {

std::string sensors_text(const client::Status& s) {
  std::string text;
  for (const auto& sensor : s.sensors) {
    text += fmt::format("{}{} {:.1f}/{:.0f} Hz {}", text.empty() ? "" : "  ", sensor.name,
                        sensor.measured_rate_hz, sensor.expected_rate_hz, sensor.status);
  }
  return text.empty() ? "none reported" : text;
}

}  // namespace

std::string judge_counts(const sim_world::JudgeResult& j) {
  int stopped = 0;
  std::string last_stop;
  for (const auto& s : j.stops) {
    if (!s.stopped) continue;
    ++stopped;
    last_stop = fmt::format(" ({:.2f}m before node {}'s line)", s.distance_m, s.node);
  }
  return fmt::format(
      "lane_crossings={} stops={}{} stop_signs_run={} red_lights_run={} collisions={} "
      "not_yielded={} over_limit={} ({:.1f}s)",
      j.lane_crossings, stopped, last_stop, j.stop_signs_run, j.red_lights_run, j.collisions,
      j.pedestrians_not_yielded, j.speeding_episodes, j.speeding_s);
}

std::string Observer::view_block() const {
  const auto st = status();
  const auto v = vehicle();
  const double length = route_.length_m();
  std::string faults = "none";
  if (st && !st->faults.empty()) {
    faults.clear();
    for (const auto& f : st->faults) faults += (faults.empty() ? "" : ", ") + f;
  }
  std::string text;
  text += fmt::format(" zeusd   {:<9}  commander {}  faults: {}\n",
                      st ? safety::to_string(st->mode) : "(no status yet)",
                      st && !st->commander_name.empty() ? st->commander_name : "-", faults);
  text += v ? fmt::format(
                  " car     speed {:5.2f} m/s  steer {:+.3f} rad  gear {}  throttle {:.2f}  brake "
                  "{:.2f}\n",
                  v->speed_mps, v->steer_rad, vehicle::to_string(v->gear), v->throttle_fraction,
                  v->brake_fraction)
            : std::string(" car     (no vehicle state yet)\n");
  text += fmt::format(" sensors {}\n", st ? sensors_text(*st) : "-");
  text += fmt::format(
      " route   {:6.1f} / {:.1f} m ({:3.0f} %)  driven {:.1f} m  engaged {:.0f} of {:.0f} s\n",
      progress_m_, length, length > 0 ? 100.0 * progress_m_ / length : 0.0, distance_m_, engaged_s_,
      observed_s_);
  text += fmt::format(" judge   {}\n", judge_ ? judge_counts(*judge_) : "(no verdict yet)");
  return text;
}

std::string Observer::status_line() const {
  const auto st = status();
  const auto v = vehicle();
  std::string sensors;
  if (st) {
    for (const auto& s : st->sensors)
      sensors += fmt::format(" {}={:.1f}Hz", s.name, s.measured_rate_hz);
  }
  return fmt::format(
      "t={:.0f}s mode={} speed={:.2f} steer={:+.3f}{} route={:.0f}/{:.0f}m faults={} judge: {}",
      observed_s_, st ? safety::to_string(st->mode) : "-", v ? v->speed_mps : 0.0,
      v ? v->steer_rad : 0.0, sensors, progress_m_, route_.length_m(), st ? st->faults.size() : 0,
      judge_ ? judge_counts(*judge_) : "-");
}

}  // namespace zeus::bench
