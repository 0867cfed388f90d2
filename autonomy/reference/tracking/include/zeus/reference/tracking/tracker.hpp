// Multi-object tracking in the map frame, as aUToTrack does it: each track is a linear Kalman
// filter with a constant-velocity model on (x, y, z, vx, vy) (z is a random walk: objects keep
// to the ground); detections are associated greedily, nearest first, inside a static gate per
// class; an unassociated detection starts a tentative track that must be seen `confirm_hits`
// times within its trial period; a track is dropped when it has gone unseen for `max_coast`
// (checked lazily, at the next update); size and confidence are smoothed by alpha-beta filters.
// A track's class is the latest classified detection's: the nearer the object, the more of it
// the sensor resolves.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace zeus::reference {

enum class ObjectClass : std::uint8_t { kUnknown, kPedestrian, kVehicle, kAnimal };

struct Detection {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // centroid, map frame
  Eigen::Vector3d size = Eigen::Vector3d::Zero();      // length, width, height
  double confidence = 1;
  ObjectClass object_class = ObjectClass::kUnknown;
};

// alpha-beta filter on one scalar: a value and its rate.
struct AlphaBeta {
  double value = 0, rate = 0;
  void update(double measured, double dt, double alpha, double beta);
};

struct TrackerConfig {
  double gate_pedestrian = 0.5;  // m, between prediction and detection (at 10 Hz)
  double gate_vehicle = 2.0;
  double gate_animal = 1.5;  // a deer bolts at 6 m/s: 0.6 m a frame, faster than the filter turns
  double gate_other = 1.0;
  double accel_noise = 0.5;     // m/s^2, white acceleration driving the velocity
  double z_noise = 0.1;         // m/sqrt(s), the height's random walk
  double measurement_xy = 0.1;  // m, detection position sigma
  double measurement_z = 0.2;
  double initial_speed_sigma = 1.5;  // m/s, a new track's velocity uncertainty
  int confirm_hits = 3;              // detections needed to confirm...
  double trial_period = 0.5;         // ...within this long after the first one
  double max_coast = 1.0;            // s unseen before a confirmed track is dropped
  double size_alpha = 0.3, size_beta = 0.0;
  double confidence_alpha = 0.3, confidence_beta = 0.0;
};

struct Track {
  std::uint64_t id = 0;
  ObjectClass object_class = ObjectClass::kUnknown;
  Eigen::Matrix<double, 5, 1> state = Eigen::Matrix<double, 5, 1>::Zero();  // x y z vx vy
  Eigen::Matrix<double, 5, 5> covariance = Eigen::Matrix<double, 5, 5>::Identity();
  double time = 0;  // of the state
  double first_seen = 0, last_seen = 0;
  int hits = 0;
  bool confirmed = false;
  AlphaBeta size[3];
  AlphaBeta confidence;

  Eigen::Vector3d position() const { return state.head<3>(); }
  Eigen::Vector2d velocity() const { return state.tail<2>(); }
};

class Tracker {
 public:
  explicit Tracker(TrackerConfig config) : config_(config) {}

  // One frame of detections at `time` (s, non-decreasing; an earlier time is ignored).
  void update(double time, const std::vector<Detection>& detections);
  const std::vector<Track>& tracks() const { return tracks_; }
  std::vector<Track> confirmed() const;
  const TrackerConfig& config() const { return config_; }

 private:
  double gate(ObjectClass c) const;
  void predict(Track& track, double time) const;
  void correct(Track& track, const Detection& d) const;

  TrackerConfig config_;
  std::vector<Track> tracks_;
  std::uint64_t next_id_ = 1;
  double last_time_ = -1e300;
};

// The track's positions at from + dt, ..., from + steps * dt under constant velocity.
std::vector<Eigen::Vector3d> predict_positions(const Track& track, double from, int steps,
                                               double dt);

}  // namespace zeus::reference
