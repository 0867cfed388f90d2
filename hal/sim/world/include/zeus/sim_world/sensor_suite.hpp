// The car's sensors rendered from a Session: Velodyne data and position packets, camera frames
// as JPEG, and GNSS epochs (NMEA or OEM7), each in its real wire bytes, handed to a sink. Each
// stream sends what is due up to a time and keeps its own schedule, so one thread can run
// them all in lockstep or each can run on its own thread in real time. UTC stamps are
// utc_base_ns + simulated time.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "zeus/gnss/local_frame.hpp"
#include "zeus/gnss_sim/emitter.hpp"
#include "zeus/sim_world/camera_renderer.hpp"
#include "zeus/sim_world/gnss_model.hpp"
#include "zeus/sim_world/lidar_renderer.hpp"
#include "zeus/sim_world/rig.hpp"
#include "zeus/sim_world/session.hpp"

namespace zeus::sim_world {

using ByteSink = std::function<void(std::span<const std::uint8_t>)>;

// A scene and its caster, rebuilt when the world has moved on by more than `period_ns`.
class SceneCache {
 public:
  explicit SceneCache(std::int64_t period_ns = 10'000'000) : period_ns_(period_ns) {}
  const WorldSnapshot& at(const Session& session, std::int64_t t_ns);
  const RayCaster& caster() const { return *caster_; }

 private:
  std::int64_t period_ns_;
  std::int64_t taken_ns_ = -1;
  WorldSnapshot snapshot_;
  std::unique_ptr<GridCaster> caster_;
};

Pose pose_of(const TimedPose& p);

class LidarStream {
 public:
  LidarStream(LidarRig rig, std::int64_t utc_base_ns);
  // Sends the data packets whose first firing is at or before t_ns (and a position packet at
  // each whole UTC second); while `stopped`, packets due are skipped, not sent later.
  void run_until(const Session& session, std::int64_t t_ns, bool stopped, const ByteSink& data,
                 const ByteSink& position);
  std::uint64_t packets() const { return packets_; }
  std::uint64_t rays_cast() const { return renderer_.rays_cast(); }
  // The UTC stamp of the data packet handed to the sink last (inside the sink: the one it has).
  std::int64_t last_packet_utc_ns() const { return last_packet_utc_ns_; }

 private:
  LidarRenderer renderer_;
  std::int64_t utc_base_ns_;
  double period_ns_;
  std::uint64_t next_ = 0;
  std::int64_t next_position_s_ = 0;
  std::uint64_t packets_ = 0;
  std::int64_t last_packet_utc_ns_ = 0;
  SceneCache cache_;
  std::unique_ptr<gnss::LocalFrame> frame_;
};

class CameraStream {
 public:
  explicit CameraStream(const CameraSetup& config);
  // Renders and encodes the frames due up to t_ns (only the newest when several are due: a
  // camera that fell behind drops frames, it does not queue them).
  void run_until(const Session& session, std::int64_t t_ns, bool stopped, const ByteSink& jpeg);
  std::uint64_t frames() const { return frames_; }
  // When the next frame is due (simulated ns): a real-time caller sleeps until then.
  std::int64_t next_due_ns() const {
    return static_cast<std::int64_t>(std::ceil(static_cast<double>(next_) * period_ns_));
  }

 private:
  CameraRenderer renderer_;
  double period_ns_;
  int quality_;
  std::uint64_t next_ = 0;
  std::uint64_t frames_ = 0;
};

struct GnssStreamOptions {
  gnss_sim::EmitterOptions emitter;
  double rate_hz = 10;
};

class GnssStream {
 public:
  GnssStream(const Map& map, const SensorRig& rig, const GnssNoise& noise, std::uint64_t seed,
             GnssStreamOptions options, std::int64_t utc_base_ns);
  void run_until(const Session& session, std::int64_t t_ns, const ByteSink& bytes);
  std::uint64_t epochs() const { return epochs_; }
  // The last epoch's solution (status views, tests).
  const GnssSample& last() const { return last_; }

 private:
  gnss::LocalFrame frame_;
  Vec3 antenna_;
  GnssModel model_;
  gnss_sim::Emitter emitter_;
  std::int64_t period_ns_;
  std::int64_t utc_base_ns_;
  std::uint64_t next_ = 0;
  std::uint64_t epochs_ = 0;
  GnssSample last_;
};

}  // namespace zeus::sim_world
