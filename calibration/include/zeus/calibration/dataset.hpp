// A folder of calibration pairs: each image (PNG/JPG) with the cloud of the same name (PCD or
// text), either side by side or in images/ and pcd/ (or clouds/) subfolders.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "zeus/calibration/board.hpp"
#include "zeus/calibration/camera_model.hpp"
#include "zeus/calibration/corners.hpp"
#include "zeus/calibration/extrinsics.hpp"

namespace zeus::calibration {

struct PairFiles {
  std::string name;
  std::filesystem::path image;
  std::filesystem::path cloud;  // empty for an intrinsics-only folder
};

// `cloud_suffix` is appended to the image's stem to name its cloud ("_full" for pose1_full.pcd).
// Throws InputError if the folder does not exist or holds no images.
std::vector<PairFiles> find_pairs(const std::filesystem::path& dir, const std::string& cloud_suffix,
                                  bool need_clouds);

// Loads every pair, finds the corners, the camera's board pose and the LIDAR candidates, on
// `threads` threads. A pair that cannot be used keeps its reason in `skipped`.
std::vector<PoseInput> load_poses(const std::vector<PairFiles>& pairs, const CameraModel& camera,
                                  const BoardSpec& board, const ExtrinsicsOptions& options,
                                  const DetectionOptions& detection, int threads,
                                  const std::function<void(std::size_t done)>& progress = {});

}  // namespace zeus::calibration
