#include "zeus/sim_world/sensor_suite.hpp"

#include <cmath>
#include <numbers>
#include <opencv2/imgcodecs.hpp>

namespace zeus::sim_world {

Pose pose_of(const TimedPose& p) {
  return Pose::planar(p.x, p.y, p.yaw);
}

const WorldSnapshot& SceneCache::at(const Session& session, std::int64_t t_ns) {
  if (taken_ns_ < 0 || t_ns >= taken_ns_ + period_ns_ || t_ns < taken_ns_) {
    caster_.reset();
    snapshot_ = session.snapshot(t_ns);
    caster_ = std::make_unique<GridCaster>(snapshot_.scene);
    taken_ns_ = t_ns;
  }
  return snapshot_;
}

LidarStream::LidarStream(LidarRig rig, std::int64_t utc_base_ns)
    : renderer_(std::move(rig), utc_base_ns),
      utc_base_ns_(utc_base_ns),
      period_ns_(1e9 / renderer_.packets_per_second()),
      next_position_s_(utc_base_ns / 1'000'000'000 + 1) {}

void LidarStream::run_until(const Session& session, std::int64_t t_ns, bool stopped,
                            const ByteSink& data, const ByteSink& position) {
  std::array<std::uint8_t, lidar::kDataPacketBytes> packet{};
  std::array<std::uint8_t, lidar::kPositionPacketBytes> pps{};
  for (;;) {
    const auto offset = static_cast<std::int64_t>(static_cast<double>(next_) * period_ns_);
    if (offset > t_ns) break;
    const std::int64_t utc = utc_base_ns_ + offset;
    ++next_;
    if (stopped) continue;
    if (position && utc / 1'000'000'000 >= next_position_s_) {
      if (!frame_) {
        const MapOrigin& o = session.map().origin;
        frame_ = std::make_unique<gnss::LocalFrame>(
            gnss::LocalFrameConfig{o.lat_deg, o.lon_deg, o.alt_hae_m, {0, 0, 0}});
      }
      const TimedPose p = session.pose_at(offset);
      const auto geo = frame_->to_geodetic({p.x, p.y, 0});
      renderer_.position_packet(utc, geo[0], geo[1], pps);
      position(pps);
      next_position_s_ = utc / 1'000'000'000 + 1;
    }
    const WorldSnapshot& snapshot = cache_.at(session, offset);
    const std::int64_t base = utc_base_ns_;
    renderer_.data_packet(
        utc, cache_.caster(),
        [&](std::int64_t firing_utc) { return pose_of(snapshot.poses.at(firing_utc - base)); },
        packet);
    last_packet_utc_ns_ = utc;
    data(packet);
    ++packets_;
  }
}

CameraStream::CameraStream(const CameraSetup& config)
    : renderer_(config.rig), period_ns_(1e9 / config.rate_hz), quality_(config.jpeg_quality) {}

void CameraStream::run_until(const Session& session, std::int64_t t_ns, bool stopped,
                             const ByteSink& jpeg) {
  std::optional<std::uint64_t> due;
  while (static_cast<double>(next_) * period_ns_ <= static_cast<double>(t_ns)) due = next_++;
  if (!due || stopped) return;
  const auto frame_ns = static_cast<std::int64_t>(static_cast<double>(*due) * period_ns_);
  const WorldSnapshot snapshot = session.snapshot(frame_ns);
  const cv::Mat image =
      renderer_.render(snapshot.scene, pose_of(snapshot.poses.at(frame_ns)), *due);
  std::vector<std::uint8_t> bytes;
  cv::imencode(".jpg", image, bytes, {cv::IMWRITE_JPEG_QUALITY, quality_});
  jpeg(bytes);
  ++frames_;
}

GnssStream::GnssStream(const Map& map, const SensorRig& rig, const GnssNoise& noise,
                       std::uint64_t seed, GnssStreamOptions options, std::int64_t utc_base_ns)
    : frame_({map.origin.lat_deg, map.origin.lon_deg, map.origin.alt_hae_m, {0, 0, 0}}),
      antenna_(rig.gnss_antenna),
      model_(noise, seed),
      emitter_(options.emitter),
      period_ns_(static_cast<std::int64_t>(std::llround(1e9 / options.rate_hz))),
      utc_base_ns_(utc_base_ns) {}

void GnssStream::run_until(const Session& session, std::int64_t t_ns, const ByteSink& bytes) {
  while (static_cast<std::int64_t>(next_) * period_ns_ <= t_ns) {
    const std::int64_t epoch_ns = static_cast<std::int64_t>(next_++) * period_ns_;
    const SensorFaults faults = session.faults_at(epoch_ns);
    const TimedPose p = session.pose_at(epoch_ns);
    const Vec3 antenna = pose_of(p).apply(antenna_);
    const bool sky = !faults.gnss_outage && !session.map().in_tunnel({antenna.x, antenna.y});
    last_ = model_.epoch(static_cast<double>(epoch_ns) * 1e-9, sky);
    if (faults.gnss_stopped) continue;
    const Vec2 reported = Vec2{antenna.x, antenna.y} + last_.error_m + faults.gnss_offset_m;
    const auto geo = frame_.to_geodetic({reported.x, reported.y, antenna.z});
    gnss_sim::TrajectoryPoint point;
    point.lat_deg = geo[0];
    point.lon_deg = geo[1];
    point.alt_hae_m = geo[2];
    point.east_mps = p.speed_mps * std::cos(p.yaw);
    point.north_mps = p.speed_mps * std::sin(p.yaw);
    // Heading clockwise from north, of the car's x axis.
    point.heading_rad =
        std::fmod(std::numbers::pi / 2 - p.yaw + 4 * std::numbers::pi, 2 * std::numbers::pi);
    point.yaw_rate_radps = p.yaw_rate_radps;
    const auto out = emitter_.epoch(point, utc_base_ns_ + epoch_ns, last_.solution);
    bytes(out);
    ++epochs_;
  }
}

}  // namespace zeus::sim_world
