#include "zeus/reference/tracking/tracker.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <tuple>

namespace zeus::reference {

void AlphaBeta::update(double measured, double dt, double alpha, double beta) {
  const double predicted = value + rate * dt;
  const double residual = measured - predicted;
  value = predicted + alpha * residual;
  if (dt > 0) rate += beta * residual / dt;
}

double Tracker::gate(ObjectClass c) const {
  switch (c) {
    case ObjectClass::kPedestrian:
      return config_.gate_pedestrian;
    case ObjectClass::kVehicle:
      return config_.gate_vehicle;
    case ObjectClass::kAnimal:
      return config_.gate_animal;
    default:
      return config_.gate_other;
  }
}

void Tracker::predict(Track& t, double time) const {
  const double dt = time - t.time;
  if (dt <= 0) return;
  Eigen::Matrix<double, 5, 5> f = Eigen::Matrix<double, 5, 5>::Identity();
  f(0, 3) = dt;
  f(1, 4) = dt;
  // White acceleration in x and y (the discretised continuous model), random walk in z.
  const double q = config_.accel_noise * config_.accel_noise;
  Eigen::Matrix<double, 5, 5> qm = Eigen::Matrix<double, 5, 5>::Zero();
  for (int i = 0; i < 2; ++i) {
    qm(i, i) = q * dt * dt * dt / 3;
    qm(i, 3 + i) = qm(3 + i, i) = q * dt * dt / 2;
    qm(3 + i, 3 + i) = q * dt;
  }
  qm(2, 2) = config_.z_noise * config_.z_noise * dt;
  t.state = f * t.state;
  t.covariance = f * t.covariance * f.transpose() + qm;
  t.time = time;
}

void Tracker::correct(Track& t, const Detection& d) const {
  Eigen::Matrix<double, 3, 5> h = Eigen::Matrix<double, 3, 5>::Zero();
  h.leftCols<3>().setIdentity();
  const Eigen::Vector3d r(config_.measurement_xy, config_.measurement_xy, config_.measurement_z);
  const Eigen::Matrix3d s =
      h * t.covariance * h.transpose() + Eigen::Matrix3d(r.cwiseAbs2().asDiagonal());
  const Eigen::Matrix<double, 5, 3> k = t.covariance * h.transpose() * s.inverse();
  t.state += k * (d.position - h * t.state);
  // Joseph form: stays symmetric positive definite.
  const Eigen::Matrix<double, 5, 5> ikh = Eigen::Matrix<double, 5, 5>::Identity() - k * h;
  t.covariance = ikh * t.covariance * ikh.transpose() +
                 k * Eigen::Matrix3d(r.cwiseAbs2().asDiagonal()) * k.transpose();
}

void Tracker::update(double time, const std::vector<Detection>& detections) {
  if (time < last_time_) return;
  last_time_ = time;

  // Lazy deletion: tentative tracks that failed their trial, confirmed ones unseen too long.
  std::erase_if(tracks_, [&](const Track& t) {
    if (!t.confirmed) return time - t.first_seen > config_.trial_period;
    return time - t.last_seen > config_.max_coast;
  });
  for (Track& t : tracks_) predict(t, time);

  // Greedy nearest-neighbour association inside the gate.
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < tracks_.size(); ++i)
    for (std::size_t j = 0; j < detections.size(); ++j) {
      const double d = (tracks_[i].state.head<2>() - detections[j].position.head<2>()).norm();
      const ObjectClass c = tracks_[i].object_class != ObjectClass::kUnknown
                                ? tracks_[i].object_class
                                : detections[j].object_class;
      if (d <= gate(c)) pairs.emplace_back(d, i, j);
    }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> track_used(tracks_.size()), detection_used(detections.size());
  for (const auto& [d, i, j] : pairs) {
    if (track_used[i] || detection_used[j]) continue;
    track_used[i] = detection_used[j] = true;
    Track& t = tracks_[i];
    const Detection& det = detections[j];
    const double since = time - t.last_seen;
    correct(t, det);
    for (int a = 0; a < 3; ++a)
      t.size[a].update(det.size[a], since, config_.size_alpha, config_.size_beta);
    t.confidence.update(det.confidence, since, config_.confidence_alpha, config_.confidence_beta);
    t.last_seen = time;
    ++t.hits;
    if (!t.confirmed && t.hits >= config_.confirm_hits) t.confirmed = true;
    if (det.object_class != ObjectClass::kUnknown) t.object_class = det.object_class;
  }

  // Each unassociated detection starts a tentative track at rest.
  for (std::size_t j = 0; j < detections.size(); ++j) {
    if (detection_used[j]) continue;
    const Detection& det = detections[j];
    Track t;
    t.id = next_id_++;
    t.object_class = det.object_class;
    t.state.head<3>() = det.position;
    t.covariance.setZero();
    t.covariance.diagonal() << config_.measurement_xy * config_.measurement_xy,
        config_.measurement_xy * config_.measurement_xy,
        config_.measurement_z * config_.measurement_z,
        config_.initial_speed_sigma * config_.initial_speed_sigma,
        config_.initial_speed_sigma * config_.initial_speed_sigma;
    t.time = t.first_seen = t.last_seen = time;
    t.hits = 1;
    t.confirmed = config_.confirm_hits <= 1;
    for (int a = 0; a < 3; ++a) t.size[a].value = det.size[a];
    t.confidence.value = det.confidence;
    tracks_.push_back(t);
  }
}

std::vector<Track> Tracker::confirmed() const {
  std::vector<Track> out;
  for (const Track& t : tracks_)
    if (t.confirmed) out.push_back(t);
  return out;
}

std::vector<Eigen::Vector3d> predict_positions(const Track& track, double from, int steps,
                                               double dt) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<std::size_t>(std::max(steps, 0)));
  for (int k = 1; k <= steps; ++k) {
    const double tau = from + k * dt - track.time;
    out.push_back({track.state[0] + track.state[3] * tau, track.state[1] + track.state[4] * tau,
                   track.state[2]});
  }
  return out;
}

}  // namespace zeus::reference
