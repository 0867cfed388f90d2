#include "zeus/reference/common/speed_profile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace zeus::reference {

Kinematics piece_end(const SpeedPiece& p) {
  return {p.s0 + p.v0 * p.duration + 0.5 * p.accel * p.duration * p.duration,
          p.v0 + p.accel * p.duration, p.accel};
}

SpeedProfile::SpeedProfile(std::vector<SpeedPiece> pieces) : pieces_(std::move(pieces)) {
  for (std::size_t i = 0; i < pieces_.size(); ++i) {
    const SpeedPiece& p = pieces_[i];
    const Kinematics end = piece_end(p);
    if (p.duration < 0 || p.v0 < -1e-9 || end.v < -1e-6)
      throw std::invalid_argument("speed profile: piece " + std::to_string(i) +
                                  " has a negative duration or speed");
    if (i + 1 < pieces_.size()) {
      const SpeedPiece& q = pieces_[i + 1];
      if (std::abs(q.s0 - end.s) > 1e-6 || std::abs(q.v0 - end.v) > 1e-6)
        throw std::invalid_argument("speed profile: piece " + std::to_string(i + 1) +
                                    " does not start where piece " + std::to_string(i) + " ends");
    }
  }
}

double SpeedProfile::duration() const {
  double t = 0;
  for (const SpeedPiece& p : pieces_) t += p.duration;
  return t;
}

double SpeedProfile::end_s() const {
  return pieces_.empty() ? 0 : piece_end(pieces_.back()).s;
}

Kinematics SpeedProfile::at_time(double t) const {
  if (pieces_.empty()) return {};
  t = std::max(t, 0.0);
  for (const SpeedPiece& p : pieces_) {
    if (t <= p.duration) {
      return {p.s0 + p.v0 * t + 0.5 * p.accel * t * t, std::max(0.0, p.v0 + p.accel * t), p.accel};
    }
    t -= p.duration;
  }
  const Kinematics end = piece_end(pieces_.back());
  return {end.s + end.v * t, std::max(0.0, end.v), 0.0};
}

double SpeedProfile::speed_at(double s) const {
  for (const SpeedPiece& p : pieces_) {
    const Kinematics end = piece_end(p);
    if (s <= end.s) {
      // v^2 is linear in s on a constant-acceleration piece.
      const double v2 = p.v0 * p.v0 + 2 * p.accel * (s - p.s0);
      return std::sqrt(std::max(0.0, v2));
    }
  }
  return pieces_.empty() ? 0 : std::max(0.0, piece_end(pieces_.back()).v);
}

}  // namespace zeus::reference
