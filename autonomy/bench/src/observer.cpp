#include "zeus/bench/observer.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

namespace zeus::bench {

Observer::Observer(const client::Route& route, std::filesystem::path truth,
                   std::chrono::steady_clock::time_point truth_start)
    : route_(route), truth_path_(std::move(truth)), truth_start_(truth_start) {}

void Observer::connect(const std::filesystem::path& stop_socket) {
  client::ClientConfig config{.name = "bench-view"};
  config.supervisor_socket = stop_socket.string();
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
  const auto start = route_.points().front();
  const double c = std::cos(route_.start_heading_rad()), s = std::sin(route_.start_heading_rad());
  bool engaged = false;
  if (const auto st = status()) engaged = st->mode == client::Mode::kEngaged;
  for (auto nl = truth_partial_.find('\n'); nl != std::string::npos;
       nl = truth_partial_.find('\n')) {
    const std::string line = truth_partial_.substr(0, nl);
    truth_partial_.erase(0, nl + 1);
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.contains("x_m")) continue;
    // The simulated car starts at its origin facing +x: that is the route's start pose.
    const double lx = j.value("x_m", 0.0), ly = j.value("y_m", 0.0);
    TruthSample sample{
        j.value("t_s", 0.0),       start.x + c * lx - s * ly,
        start.y + s * lx + c * ly, j.value("yaw_rad", 0.0) + route_.start_heading_rad(),
        j.value("speed_mps", 0.0), engaged};
    if (!trail_.empty())
      distance_m_ += std::hypot(sample.x - trail_.back().x, sample.y - trail_.back().y);
    max_speed_ = std::max(max_speed_, std::abs(sample.speed_mps));
    const auto place = route_.locate({sample.x, sample.y}, std::max(0.0, progress_m_ - 5.0));
    if (std::abs(place.offset_m) < 5.0) progress_m_ = std::max(progress_m_, place.along_m);
    trail_.push_back(sample);
  }
}

void Observer::poll() {
  read_truth();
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
  text += " judge   (none: the separate device simulators have no judge)\n";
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
      "t={:.0f}s mode={} speed={:.2f} steer={:+.3f}{} route={:.0f}/{:.0f}m faults={}", observed_s_,
      st ? safety::to_string(st->mode) : "-", v ? v->speed_mps : 0.0, v ? v->steer_rad : 0.0,
      sensors, progress_m_, route_.length_m(), st ? st->faults.size() : 0);
}

}  // namespace zeus::bench
