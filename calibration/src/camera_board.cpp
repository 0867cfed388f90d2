#include "zeus/calibration/camera_board.hpp"

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <fmt/format.h>

#include <opencv2/calib3d.hpp>

#include "corner_residual.hpp"

namespace zeus::calibration {

Eigen::Matrix3d CameraBoard::rotation() const {
  const double angle = rvec.norm();
  if (angle < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, rvec / angle).toRotationMatrix();
}

void CameraBoard::update_derived(const BoardSpec& board) {
  const Eigen::Matrix3d r = rotation();
  normal = r.col(2);
  distance = normal.dot(tvec);
  if (distance < 0) {
    normal = -normal;
    distance = -distance;
  }
  const Eigen::Vector2d c = board.centre();
  centre = r * Eigen::Vector3d(c.x(), c.y(), 0) + tvec;
  const auto o = board.outline();
  for (std::size_t i = 0; i < 4; ++i) outline[i] = r * o[i] + tvec;
  // First-order propagation: distance d = n . t, normal n = R e_z.
  Eigen::Matrix<double, 1, 6> jd = Eigen::Matrix<double, 1, 6>::Zero();
  jd.tail<3>() = normal.transpose();
  sigma_distance_m = std::sqrt(std::max(0.0, (jd * covariance * jd.transpose())(0, 0)));
  const Eigen::Matrix3d rot_cov = covariance.topLeftCorner<3, 3>();
  // Rotations about the normal do not tilt it; the other two directions do.
  const Eigen::Matrix3d p = Eigen::Matrix3d::Identity() - normal * normal.transpose();
  sigma_normal_rad = std::sqrt(std::max(0.0, (p * rot_cov * p).trace() / 2.0));
}

double reprojection_rms(const CameraModel& camera, const BoardSpec& board,
                        const std::vector<cv::Point2d>& corners, const Eigen::Vector3d& rvec,
                        const Eigen::Vector3d& tvec) {
  const auto object = board_corners(board);
  const double k[5] = {camera.fx, camera.fy, camera.cx, camera.cy, camera.skew};
  double sum = 0;
  for (std::size_t i = 0; i < object.size(); ++i) {
    const double x[3] = {object[i].x, object[i].y, object[i].z};
    double p[3];
    ceres::AngleAxisRotatePoint(rvec.data(), x, p);
    for (int j = 0; j < 3; ++j) p[j] += tvec[j];
    double uv[2];
    if (!project_point(camera.model, k, camera.distortion.data(), p, uv)) return 1e9;
    sum += std::pow(uv[0] - corners[i].x, 2) + std::pow(uv[1] - corners[i].y, 2);
  }
  return std::sqrt(sum / static_cast<double>(object.size()));
}

std::optional<CameraBoard> estimate_camera_board(const CameraModel& camera, const BoardSpec& board,
                                                 const std::vector<cv::Point2d>& corners,
                                                 std::string& reason) {
  const auto object = board_corners(board);
  if (corners.size() != object.size()) {
    reason = fmt::format("{} corners, the board has {}", corners.size(), object.size());
    return std::nullopt;
  }
  const auto normalised = camera.undistort_normalised(corners);
  cv::Mat rvec_cv, tvec_cv;
  bool ok = false;
  try {
    ok = cv::solvePnP(object, normalised, cv::Matx33d::eye(), cv::noArray(), rvec_cv, tvec_cv,
                      false, cv::SOLVEPNP_IPPE);
  } catch (const cv::Exception& e) {
    reason = fmt::format("PnP failed: {}", e.msg);
    return std::nullopt;
  }
  if (!ok) {
    reason = "PnP found no board pose";
    return std::nullopt;
  }
  CameraBoard out;
  for (int i = 0; i < 3; ++i) {
    out.rvec[i] = rvec_cv.at<double>(i);
    out.tvec[i] = tvec_cv.at<double>(i);
  }
  if (out.tvec.z() <= 0) {
    reason = "PnP put the board behind the camera";
    return std::nullopt;
  }
  ceres::Problem problem;
  for (std::size_t i = 0; i < object.size(); ++i) {
    problem.AddResidualBlock(CornerResidual::create(camera, object[i], corners[i], 1.0), nullptr,
                             out.rvec.data(), out.tvec.data());
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 50;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  out.corners_px = corners;
  out.rms_px = reprojection_rms(camera, board, corners, out.rvec, out.tvec);
  const double dof = 2.0 * static_cast<double>(object.size()) - 6.0;
  out.sigma_px = std::sqrt(2.0 * summary.final_cost / dof);
  ceres::Covariance::Options cov_options;
  cov_options.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance covariance(cov_options);
  std::vector<std::pair<const double*, const double*>> blocks = {
      {out.rvec.data(), out.rvec.data()},
      {out.rvec.data(), out.tvec.data()},
      {out.tvec.data(), out.tvec.data()}};
  if (covariance.Compute(blocks, &problem)) {
    double rr[9], rt[9], tt[9];
    covariance.GetCovarianceBlock(out.rvec.data(), out.rvec.data(), rr);
    covariance.GetCovarianceBlock(out.rvec.data(), out.tvec.data(), rt);
    covariance.GetCovarianceBlock(out.tvec.data(), out.tvec.data(), tt);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        out.covariance(i, j) = rr[i * 3 + j];
        out.covariance(i, 3 + j) = rt[i * 3 + j];
        out.covariance(3 + j, i) = rt[i * 3 + j];
        out.covariance(3 + i, 3 + j) = tt[i * 3 + j];
      }
    }
    // Unit-weight residuals: scale by the measured corner noise.
    out.covariance *= out.sigma_px * out.sigma_px;
  }
  out.update_derived(board);
  return out;
}

}  // namespace zeus::calibration
