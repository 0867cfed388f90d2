// The process's bird's-eye snapshot (--snapshot DIR): one PNG of what it saw and planned, in
// the vehicle frame (x forward up the image, y left), 10 px per metre, 50 m ahead, 10 m behind
// and 20 m to each side: the revolution's points (ground grey, obstacles white), the clusters'
// boxes coloured by class, the tracks with their velocity and constant-velocity prediction, the
// local path, the planned stop and a line of text (time, speed, what the plan stops for).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "zeus/reference/common/path.hpp"
#include "zeus/reference/localisation/localiser.hpp"
#include "zeus/reference/perception/lidar_perception.hpp"
#include "zeus/reference/tracking/tracker.hpp"

namespace zeus::reference::process {

struct SnapshotTrack {
  Track track;
  std::vector<Eigen::Vector3d> prediction;  // map frame
};

struct SnapshotInput {
  Pose2 pose;                                 // map frame
  const std::vector<Eigen::Vector3f>* cloud;  // vehicle frame
  const PerceptionResult* perception;         // on that cloud
  std::vector<ObjectClass> cluster_classes;   // per perception cluster
  std::vector<SnapshotTrack> tracks;
  const Path* path;
  double stop_target_s = -1;  // arc length the plan comes to rest at (< 0: none drawn)
  std::string caption;
};

// Throws hal::ConfigError when the file cannot be written.
void write_snapshot(const std::filesystem::path& file, const SnapshotInput& in);

}  // namespace zeus::reference::process
