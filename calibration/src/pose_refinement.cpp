#include "zeus/calibration/pose_refinement.hpp"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <cmath>
#include <opencv2/calib3d.hpp>

namespace zeus::calibration {
namespace {

// One corner's reprojection residual; templated so Ceres differentiates it automatically.
struct CornerResidual {
  PinholeCamera camera;
  cv::Point3d corner;
  cv::Point2d observed;

  template <typename T>
  bool operator()(const T* rvec, const T* tvec, T* residual) const {
    const T board[3] = {T(corner.x), T(corner.y), T(corner.z)};
    T cam[3];
    ceres::AngleAxisRotatePoint(rvec, board, cam);
    for (int i = 0; i < 3; ++i) cam[i] += tvec[i];
    const T x = cam[0] / cam[2];
    const T y = cam[1] / cam[2];
    const auto& d = camera.distortion;
    const T r2 = x * x + y * y;
    const T radial = T(1) + T(d[0]) * r2 + T(d[1]) * r2 * r2 + T(d[4]) * r2 * r2 * r2;
    const T xd = x * radial + T(2 * d[2]) * x * y + T(d[3]) * (r2 + T(2) * x * x);
    const T yd = y * radial + T(d[2]) * (r2 + T(2) * y * y) + T(2 * d[3]) * x * y;
    const auto& k = camera.camera_matrix;
    residual[0] = T(k(0, 0)) * xd + T(k(0, 1)) * yd + T(k(0, 2)) - T(observed.x);
    residual[1] = T(k(1, 1)) * yd + T(k(1, 2)) - T(observed.y);
    return true;
  }
};

}  // namespace

PoseFit refine_board_pose(const PinholeCamera& camera, const std::vector<cv::Point3d>& corners,
                          const std::vector<cv::Point2d>& observed, const BoardPose& initial) {
  PoseFit fit;
  fit.pose = initial;
  if (corners.size() != observed.size() || corners.size() < 4) {
    fit.rms_px = std::numeric_limits<double>::infinity();
    return fit;
  }
  ceres::Problem problem;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    auto* cost = new ceres::AutoDiffCostFunction<CornerResidual, 2, 3, 3>(
        new CornerResidual{camera, corners[i], observed[i]});
    problem.AddResidualBlock(cost, nullptr, fit.pose.rvec.val, fit.pose.tvec.val);
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 100;
  options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  fit.iterations = static_cast<int>(summary.iterations.size());
  fit.converged = summary.termination_type == ceres::CONVERGENCE;
  fit.rms_px = reprojection_rms(camera, corners, observed, fit.pose);
  return fit;
}

double reprojection_rms(const PinholeCamera& camera, const std::vector<cv::Point3d>& corners,
                        const std::vector<cv::Point2d>& observed, const BoardPose& pose) {
  if (corners.empty() || corners.size() != observed.size()) {
    return std::numeric_limits<double>::infinity();
  }
  std::vector<cv::Point2d> projected;
  cv::projectPoints(corners, pose.rvec, pose.tvec, camera.camera_matrix, camera.distortion,
                    projected);
  double sum = 0.0;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const cv::Point2d e = projected[i] - observed[i];
    sum += e.dot(e);
  }
  return std::sqrt(sum / static_cast<double>(corners.size()));
}

}  // namespace zeus::calibration
