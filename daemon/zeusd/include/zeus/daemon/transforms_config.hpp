// The `transforms:` list of zeusd's configuration: the sensors' mounting, published on
// rt/tf_static. Each entry names its frames and gives the child's pose in the parent either as
// numbers or from zeus-calib's extrinsics file, whose own frame names decide which of its two
// matrices is meant (docs/zeusd.md, "transforms"):
//   transforms:
//     - {parent: base_link, child: lidar, translation_m: [1.2, 0, 1.9], rotation_xyzw: [0, 0, 0,
//     1]}
//     - {parent: lidar, child: front, from: calib/extrinsics.yaml}
// Every bad entry is a ConfigError at its file:line:col and key: an unknown key, a non-finite
// number, a quaternion not unit within kUnitQuaternionTolerance, a frame equal to its parent, a
// second parent for a child, a cycle, a `from:` file whose frames are not the entry's.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "zeus/hal/yaml_reader.hpp"
#include "zeus/interface/transforms.hpp"

namespace zeus::daemon {

// Reads `transforms:` of zeusd's root mapping (nothing when absent).
std::vector<interface::StaticTransform> read_transforms(hal::YamlMap& root);

// The transform between the two frames of zeus-calib's extrinsics file `file` (its
// camera_frame and lidar_frame): T_camera_lidar for parent = camera, child = LIDAR, its inverse
// for parent = LIDAR, child = camera. `entry` is the configuration entry naming the file, where
// frames that do not match are reported.
interface::Transform transform_from_extrinsics(const std::filesystem::path& file,
                                               const std::string& parent, const std::string& child,
                                               const hal::YamlMap& entry);

// Where the tree and the drivers' frame_ids disagree, for zeusd's start-up warnings. Neither is
// an error: a car runs before it is calibrated, and a tree may name frames of devices zeusd
// does not drive; but either is most often a misspelt frame name, which nothing else reports.
struct FrameMismatches {
  std::vector<std::string> unplaced;     // drivers' frame_ids in no transform, in driver order
  std::vector<std::string> unpublished;  // leaves of the tree no driver stamps, in entry order
};

// Nothing when `tree` is empty (no transforms, nothing to compare: zeusd publishes none).
FrameMismatches frame_mismatches(const std::vector<interface::StaticTransform>& tree,
                                 const std::vector<std::string>& driver_frames);

}  // namespace zeus::daemon
