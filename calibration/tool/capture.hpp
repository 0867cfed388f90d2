// zeus-calib capture: image + cloud pairs from zeusd's camera and LIDAR streams, saved when the
// board has stood still.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "zeus/calibration/board.hpp"
#include "zeus/calibration/camera_model.hpp"

namespace zeus::calibration {

struct CaptureSettings {
  std::filesystem::path out;
  std::string camera = "front";  // zeusd's device names: rt/zeus/camera/<camera>/image_raw
  std::string lidar = "lidar";   // rt/zeus/lidar/<lidar>/points
  BoardSpec board;
  std::optional<CameraModel> intrinsics;  // for the observability hints; copied into `out`
  std::filesystem::path intrinsics_file;
  int count = 20;           // pairs to save, then stop
  double timeout_s = 0;     // 0 = until interrupted or `count` pairs are saved
  double steady_px = 1.0;   // corners of two consecutive images within this
  double steady_m = 0.03;   // cells of two consecutive clouds within this
  double max_skew_s = 0.2;  // image and cloud of a pair at most this far apart
};

// Returns the exit status: 0 when `count` pairs were saved (or some were, before an interrupt),
// 1 when the streams did not come or the timeout passed first.
int run_capture(const CaptureSettings& settings);

}  // namespace zeus::calibration
