#include "zeus/gnss_sim/trajectory.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numbers>
#include <stdexcept>

#include "zeus/hal/config_error.hpp"

namespace zeus::gnss_sim {
namespace {

class StaticTrajectory final : public Trajectory {
 public:
  explicit StaticTrajectory(const Origin& o) : o_(o) {}
  TrajectoryPoint at(double) const override {
    TrajectoryPoint p;
    p.lat_deg = o_.lat_deg;
    p.lon_deg = o_.lon_deg;
    p.alt_hae_m = o_.alt_hae_m;
    return p;
  }

 private:
  Origin o_;
};

class CircleTrajectory final : public Trajectory {
 public:
  CircleTrajectory(const Origin& o, double radius_m, double speed_mps)
      : frame_(gnss::LocalFrameConfig{o.lat_deg, o.lon_deg, o.alt_hae_m, {0, 0, 0}}),
        radius_m_(radius_m),
        speed_mps_(speed_mps) {
    if (!(radius_m > 0) || !std::isfinite(speed_mps)) {
      throw std::invalid_argument("circle: radius_m must be > 0 and speed_mps finite");
    }
  }
  TrajectoryPoint at(double t_s) const override {
    // Counter-clockwise seen from above, starting east of the origin.
    const double omega = speed_mps_ / radius_m_;
    const double a = omega * t_s;
    const gnss::Enu enu{radius_m_ * std::cos(a), radius_m_ * std::sin(a), 0};
    const auto geo = frame_.to_geodetic(enu);
    TrajectoryPoint p;
    p.lat_deg = geo[0];
    p.lon_deg = geo[1];
    p.alt_hae_m = geo[2];
    p.east_mps = -speed_mps_ * std::sin(a);
    p.north_mps = speed_mps_ * std::cos(a);
    p.heading_rad =
        std::fmod(std::atan2(p.east_mps, p.north_mps) + 2 * std::numbers::pi, 2 * std::numbers::pi);
    p.yaw_rate_radps = omega;
    return p;
  }

 private:
  gnss::LocalFrame frame_;
  double radius_m_;
  double speed_mps_;
};

struct Row {
  double t_s, lat_deg, lon_deg, alt_hae_m;
};

class FileTrajectory final : public Trajectory {
 public:
  explicit FileTrajectory(std::vector<Row> rows) : rows_(std::move(rows)) {}
  TrajectoryPoint at(double t_s) const override {
    const double span = rows_.back().t_s - rows_.front().t_s;
    double t = rows_.front().t_s + (span > 0 ? std::fmod(std::max(t_s, 0.0), span) : 0.0);
    std::size_t i = 0;
    while (i + 2 < rows_.size() && rows_[i + 1].t_s <= t) ++i;
    const Row& a = rows_[i];
    const Row& b = rows_[std::min(i + 1, rows_.size() - 1)];
    const double dt = b.t_s - a.t_s;
    const double f = dt > 0 ? std::clamp((t - a.t_s) / dt, 0.0, 1.0) : 0.0;
    TrajectoryPoint p;
    p.lat_deg = a.lat_deg + f * (b.lat_deg - a.lat_deg);
    p.lon_deg = a.lon_deg + f * (b.lon_deg - a.lon_deg);
    p.alt_hae_m = a.alt_hae_m + f * (b.alt_hae_m - a.alt_hae_m);
    if (dt > 0) {
      const gnss::LocalFrame frame({a.lat_deg, a.lon_deg, a.alt_hae_m, {0, 0, 0}});
      const auto e = frame.to_enu(b.lat_deg, b.lon_deg, b.alt_hae_m);
      p.east_mps = e.east_m / dt;
      p.north_mps = e.north_m / dt;
      p.up_mps = e.up_m / dt;
      p.heading_rad = std::fmod(std::atan2(p.east_mps, p.north_mps) + 2 * std::numbers::pi,
                                2 * std::numbers::pi);
    }
    return p;
  }

 private:
  std::vector<Row> rows_;
};

}  // namespace

std::unique_ptr<Trajectory> make_static(const Origin& origin) {
  return std::make_unique<StaticTrajectory>(origin);
}

std::unique_ptr<Trajectory> make_circle(const Origin& origin, double radius_m, double speed_mps) {
  return std::make_unique<CircleTrajectory>(origin, radius_m, speed_mps);
}

std::unique_ptr<Trajectory> make_from_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw hal::ConfigError(path + ": cannot open trajectory file");
  std::vector<Row> rows;
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (line.empty() || line[0] == '#' || line.starts_with("t_s")) continue;
    double v[4] = {};
    std::size_t pos = 0;
    for (int k = 0; k < 4; ++k) {
      const auto comma = line.find(',', pos);
      const auto field =
          line.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
      const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), v[k]);
      if (field.empty() || ec != std::errc{} || ptr != field.data() + field.size() ||
          !std::isfinite(v[k])) {
        static const char* kNames[] = {"t_s", "lat_deg", "lon_deg", "alt_hae_m"};
        throw hal::ConfigError(path + ":" + std::to_string(line_no) + ":" +
                               std::to_string(pos + 1) + ": " + kNames[k] + " '" + field +
                               "' is not a number");
      }
      pos = comma == std::string::npos ? line.size() : comma + 1;
    }
    if (!rows.empty() && v[0] <= rows.back().t_s) {
      throw hal::ConfigError(path + ":" + std::to_string(line_no) + ":1: t_s must increase");
    }
    if (std::fabs(v[1]) > 90 || std::fabs(v[2]) > 180) {
      throw hal::ConfigError(path + ":" + std::to_string(line_no) + ": lat/lon out of range");
    }
    rows.push_back({v[0], v[1], v[2], v[3]});
  }
  if (rows.empty()) throw hal::ConfigError(path + ": no trajectory rows");
  return std::make_unique<FileTrajectory>(std::move(rows));
}

}  // namespace zeus::gnss_sim
