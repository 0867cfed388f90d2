// Finding the board in a whole LIDAR cloud, with no hand-drawn bounds: planar segments (PCL
// RANSAC inside clusters of neighbouring returns), each scored against the board's size and
// flatness; and, once the camera's estimate can be carried into the LIDAR frame, a search
// where the camera says the board is.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "zeus/calibration/board.hpp"
#include "zeus/calibration/cloud_io.hpp"

namespace zeus::calibration {

struct BoardSearchOptions {
  double plane_threshold_m = 0.03;  // RANSAC inlier distance (about 1.5x the range noise)
  double max_rms_m = 0.03;          // a board flatter than this after the fit
  // Largest angular gap between neighbouring returns on one surface; 0 derives it from the
  // ring field (1.5x the widest gap between rings), or 0.06 rad without one.
  double neighbour_angle_rad = 0.0;
  double neighbour_range_ratio = 0.1;  // relative range jump that still joins two returns
  int min_points = 12;
  double min_coverage = 0.15;    // segment's hull area over the board's area
  double size_tolerance = 0.15;  // segment may exceed the board's diagonal by this fraction
  int max_candidates = 6;
};

struct LidarBoard {
  std::vector<Eigen::Vector3d> points;  // plane inliers
  std::vector<float> intensity;         // of each point; empty when the cloud has none
  std::vector<Eigen::Vector3d> edges;   // outermost returns of each scan line (or hull vertices)
  // With scan lines: for each edge return, the direction of the next beam on its line, which
  // missed the board (the edge lies between the two). Empty for hull vertices.
  std::vector<Eigen::Vector3d> edge_beyond;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  // unit, pointing away from the LIDAR
  double distance = 0.0;                              // origin to plane
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  double rms_m = 0.0;
  double coverage = 0.0;
  double score = 0.0;
  std::string how;  // "segmented" or "guided"
};

// A planar segment that was not taken for the board, where it was and why (for the debug
// picture of a pose whose board was not found).
struct RejectedSegment {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // LIDAR frame
  std::size_t points = 0;
  std::string why;  // short: "too small (12% of the board's area)"
};

struct BoardSearch {
  std::vector<LidarBoard> candidates;              // best first
  std::vector<std::string> rejected;               // why each other segment was not taken
  std::vector<RejectedSegment> rejected_segments;  // the same, with their positions
  int segments = 0;
};

BoardSearch find_board_candidates(const Cloud& cloud, const BoardSpec& board,
                                  const BoardSearchOptions& options);

// The board where the camera puts it: its outline (LIDAR frame) predicted from the camera pose
// and an extrinsic estimate. Empty `how` and the reason in `why` when nothing fits there.
LidarBoard find_board_near(const Cloud& cloud, const BoardSpec& board,
                           const std::array<Eigen::Vector3d, 4>& predicted_outline,
                           const BoardSearchOptions& options, std::string& why);

// Total-least-squares plane through points (normal oriented away from the origin); returns
// the RMS distance. Used for both the segments and the report.
double fit_plane(const std::vector<Eigen::Vector3d>& points, Eigen::Vector3d& normal,
                 double& distance, Eigen::Vector3d& centroid);

}  // namespace zeus::calibration
