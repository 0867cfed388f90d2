// zeus-sim's ground truth on DDS (rt/zeus/eval/ground_truth): the car, every actor, every
// signal's colour, at simulated time. For evaluation only; no client may drive on it.
#pragma once

#include <memory>

#include "zeus/interface/endpoint.hpp"
#include "zeus/sim_world/judge.hpp"
#include "zeus/sim_world/map.hpp"

namespace zeus::sim_world {

class GroundTruthPublisher {
 public:
  // On the domain ZEUS_DDS_DOMAIN names (default 0), loopback only. Throws DdsError.
  explicit GroundTruthPublisher(const Map& map);
  void publish(const JudgeSample& truth);

 private:
  const Map& map_;
  interface::Entity participant_;
  std::unique_ptr<interface::Writer<interface::GroundTruth>> writer_;
};

}  // namespace zeus::sim_world
