// Live capture of image + cloud pairs: when the board stands still, and which poses are still
// missing for good observability. The streams themselves come from zeusd (the tool's capture
// subcommand); this is what decides on them.
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "zeus/calibration/camera_board.hpp"
#include "zeus/calibration/cloud_io.hpp"

namespace zeus::calibration {

// Two consecutive images agree when every board corner moved at most `pixels`.
bool corners_agree(const std::vector<cv::Point2d>& a, const std::vector<cv::Point2d>& b,
                   double pixels);

// Two consecutive clouds agree when the scene in front of the LIDAR stood still: the mean range
// of each (ring, 1 degree of azimuth) cell, or of each 1x1 degree cell without rings, differs
// by more than `range_m` in at most `max_changed` of the cells both clouds saw (range noise
// moves single returns, a moving board a few hundred cells). `why` says how many did.
bool clouds_agree(const Cloud& a, const Cloud& b, double range_m, std::size_t max_changed,
                  std::string& why);

// Which kinds of pose the captured boards still lack (camera frame): near and far (a spread
// of distances), left and right of the image centre, and turned about both the vertical and
// the horizontal axis, each way. Empty when every kind is there.
std::vector<std::string> missing_poses(const std::vector<CameraBoard>& boards);

// Writes NAME.png and NAME.pcd into `dir` (created), the layout `extrinsics` reads.
void save_pair(const std::filesystem::path& dir, const std::string& name, const cv::Mat& image,
               const Cloud& cloud);

}  // namespace zeus::calibration
