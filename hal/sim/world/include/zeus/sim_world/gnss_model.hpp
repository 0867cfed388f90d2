// The simulated receiver's solution: which fix it has (RTK fixed in the open; after losing the
// sky, single point, then float, then fixed again as the ambiguities resolve; none in a tunnel
// or an outage) and the position error it reports with: white noise per quality plus, outside
// RTK, a slowly drifting bias (first-order Gauss-Markov). Deterministic: the same seed and the
// same epoch times give the same solutions.
#pragma once

#include <cstdint>

#include "zeus/gnss_sim/emitter.hpp"
#include "zeus/sim_world/geometry.hpp"
#include "zeus/sim_world/scenario.hpp"

namespace zeus::sim_world {

struct GnssSample {
  gnss_sim::Solution solution;
  Vec2 error_m;  // east, north: reported minus true
};

class GnssModel {
 public:
  GnssModel(GnssNoise noise, std::uint64_t seed);
  // The epoch at t_s (call with increasing t); sky: the antenna sees the sky (not in a tunnel,
  // no outage).
  GnssSample epoch(double t_s, bool sky);

 private:
  double gaussian(std::uint64_t epoch_key, int channel) const;

  GnssNoise noise_;
  std::uint64_t seed_;
  double sky_since_s_ = -1e9;  // the fix has been solid since long before t = 0
  bool had_sky_ = true;
  double last_t_s_ = 0;
  Vec2 bias_;
};

}  // namespace zeus::sim_world
