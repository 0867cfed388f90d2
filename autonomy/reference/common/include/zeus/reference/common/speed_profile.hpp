// A speed plan along a path as pieces of constant acceleration, each valid for a duration:
// the velocity planner's output and the controller's timed reference's input. Between pieces
// speed is continuous; acceleration may step (the controller's jerk limit smooths it).
#pragma once

#include <vector>

namespace zeus::reference {

struct SpeedPiece {
  double s0 = 0;        // arc length where the piece starts
  double v0 = 0;        // speed there, m/s (>= 0)
  double accel = 0;     // m/s^2, constant over the piece
  double duration = 0;  // s; a stop with a wait is a piece with v0 = 0, accel = 0
};

struct Kinematics {
  double s = 0, v = 0, accel = 0;
};

class SpeedProfile {
 public:
  SpeedProfile() = default;
  // Throws std::invalid_argument when pieces do not join (s and v continuous to 1e-6) or a
  // piece's speed would go negative.
  explicit SpeedProfile(std::vector<SpeedPiece> pieces);

  const std::vector<SpeedPiece>& pieces() const { return pieces_; }
  bool empty() const { return pieces_.empty(); }
  double duration() const;
  // Where the plan is t seconds after its start; after the last piece it holds the last
  // piece's end state (coasting at its final speed, or standing).
  Kinematics at_time(double t) const;
  // Speed when the plan first reaches arc length s (the final speed beyond its end).
  double speed_at(double s) const;
  // Arc length where the plan ends.
  double end_s() const;

 private:
  std::vector<SpeedPiece> pieces_;
};

// End state of one piece.
Kinematics piece_end(const SpeedPiece& piece);

}  // namespace zeus::reference
