#include "ground_truth.hpp"

#include <cmath>
#include <cstring>
#include <vector>

#include "zeus/interface/dds_config.hpp"
#include "zeus/interface/qos.hpp"
#include "zeus/interface/time.hpp"
#include "zeus/interface/topics.hpp"

namespace zeus::sim_world {
namespace {

const char* kind_name(JudgedKind kind) {
  switch (kind) {
    case JudgedKind::kPedestrian:
      return "pedestrian";
    case JudgedKind::kAnimal:
      return "animal";
    case JudgedKind::kVehicle:
      return "vehicle";
    case JudgedKind::kObstacle:
      return "obstacle";
  }
  return "obstacle";
}

template <std::size_t N>
void copy_bounded(char (&out)[N], const std::string& text) {
  const std::size_t n = std::min(text.size(), N - 1);
  std::memcpy(out, text.data(), n);
  out[n] = '\0';
}

}  // namespace

GroundTruthPublisher::GroundTruthPublisher(const Map& map)
    : map_(map), participant_(interface::create_participant({interface::domain_from_env(0), {}, {}})) {
  const auto qos = interface::state_qos();
  writer_ = std::make_unique<interface::Writer<interface::GroundTruth>>(
      participant_.get(), interface::topics::kEvalGroundTruth, qos.get());
}

void GroundTruthPublisher::publish(const JudgeSample& truth) {
  std::vector<interface::GroundTruthActor> actors(std::min<std::size_t>(truth.actors.size(), 256));
  for (std::size_t i = 0; i < actors.size(); ++i) {
    const JudgedActor& a = truth.actors[i];
    auto& out = actors[i];
    copy_bounded(out.name, a.name);
    copy_bounded(out.kind, kind_name(a.kind));
    out.x_m = a.position.x;
    out.y_m = a.position.y;
    out.yaw_rad = a.yaw;
    out.vx_mps = a.velocity.x;
    out.vy_mps = a.velocity.y;
    out.length_m = 2 * a.half_size.x;
    out.width_m = 2 * a.half_size.y;
  }
  std::vector<interface::GroundTruthLight> lights(
      std::min<std::size_t>(std::min(truth.lights.size(), map_.lights.size()), 128));
  for (std::size_t i = 0; i < lights.size(); ++i) {
    lights[i].node_id = map_.lights[i].node_id;
    lights[i].x_m = map_.lights[i].position.x;
    lights[i].y_m = map_.lights[i].position.y;
    lights[i].colour = static_cast<std::uint8_t>(truth.lights[i]);  // same codes as the IDL's
  }
  interface::GroundTruth sample {};
  sample.header.stamp =
      interface::to_time(static_cast<std::int64_t>(std::llround(truth.t_s * 1e9)));
  copy_bounded(sample.header.frame_id, "map");
  sample.x_m = truth.position.x;
  sample.y_m = truth.position.y;
  sample.yaw_rad = truth.yaw;
  sample.speed_mps = truth.speed_mps;
  sample.yaw_rate_radps = truth.yaw_rate_radps;
  interface::borrow(sample.actors, actors.data(), actors.size());
  interface::borrow(sample.lights, lights.data(), lights.size());
  writer_->write(sample);
}

}  // namespace zeus::sim_world
