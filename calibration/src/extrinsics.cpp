#include "zeus/calibration/extrinsics.hpp"

#include <ceres/ceres.h>
#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <numeric>
#include <random>

#include "corner_residual.hpp"
#include "extrinsics_residuals.hpp"
#include "range_walk.hpp"
#include "zeus/calibration/error.hpp"

namespace zeus::calibration {
namespace {

constexpr double kDeg = M_PI / 180.0;
// A hull vertex is never trusted to better than this, however well the first fit matched them.
constexpr double kMinHullEdgeSigma = 0.003;

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0));
}

PlanePair pair_of(const CameraBoard& c, const LidarBoard& l) {
  return {c.normal, c.distance, l.normal, l.distance};
}

// How well a LIDAR segment matches the camera's board under a transform; < 0 if it does not.
double mismatch(const RigidTransform& t, const CameraBoard& c, const LidarBoard& l,
                const BoardSpec& board, double angle_tol, double distance_tol) {
  const Eigen::Vector3d n = t.rotation * l.normal;
  const double angle = angle_between(n, c.normal);
  const Eigen::Vector3d centroid = t * l.centroid;
  const double off_plane = std::abs(c.normal.dot(centroid) - c.distance);
  const Eigen::Vector3d in_plane =
      (centroid - c.centre) - c.normal.dot(centroid - c.centre) * c.normal;
  if (angle > angle_tol || off_plane > distance_tol ||
      in_plane.norm() > board.diagonal() / 2 + 0.1) {
    return -1;
  }
  return angle / angle_tol + off_plane / distance_tol;
}

// Matches boards across the two sensors without any extrinsic guess: RANSAC over triples of
// poses, each hypothesis from the closed form, scored by how many poses then agree.
bool match_boards(const std::vector<PoseInput>& poses, const BoardSpec& board,
                  const ExtrinsicsOptions& options, RigidTransform& best) {
  std::vector<int> usable;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (poses[i].camera_ok && !poses[i].search.candidates.empty())
      usable.push_back(static_cast<int>(i));
  }
  if (usable.size() < 3) return false;
  std::mt19937 rng(1);
  int best_count = 0;
  double best_error = 1e18;
  const int iterations = 4000;
  for (int it = 0; it < iterations; ++it) {
    std::array<int, 3> pick{};
    std::array<const LidarBoard*, 3> cand{};
    std::uniform_int_distribution<std::size_t> any(0, usable.size() - 1);
    pick[0] = usable[any(rng)];
    pick[1] = usable[any(rng)];
    pick[2] = usable[any(rng)];
    if (pick[0] == pick[1] || pick[1] == pick[2] || pick[0] == pick[2]) continue;
    bool plausible = true;
    for (int k = 0; k < 3; ++k) {
      const auto& cs = poses[static_cast<std::size_t>(pick[k])].search.candidates;
      std::uniform_int_distribution<std::size_t> which(0, cs.size() - 1);
      cand[k] = &cs[which(rng)];
      const auto& cam = poses[static_cast<std::size_t>(pick[k])].camera;
      if (std::abs(cam.distance - cand[k]->distance) > options.max_baseline_m) plausible = false;
    }
    if (!plausible) continue;
    // Angles between normals do not depend on the rotation: a cheap test before solving.
    for (int a = 0; a < 3 && plausible; ++a) {
      for (int b = a + 1; b < 3; ++b) {
        const double ac = angle_between(poses[static_cast<std::size_t>(pick[a])].camera.normal,
                                        poses[static_cast<std::size_t>(pick[b])].camera.normal);
        const double al = angle_between(cand[a]->normal, cand[b]->normal);
        if (std::abs(ac - al) > 5 * kDeg) plausible = false;
      }
    }
    if (!plausible) continue;
    std::vector<PlanePair> planes;
    for (int k = 0; k < 3; ++k) {
      planes.push_back(pair_of(poses[static_cast<std::size_t>(pick[k])].camera, *cand[k]));
    }
    RigidTransform guess;
    if (!planes_closed_form(planes, guess)) continue;
    if (guess.translation.norm() > options.max_baseline_m) continue;
    int count = 0;
    double error = 0;
    for (int i : usable) {
      double best_here = -1;
      for (const auto& l : poses[static_cast<std::size_t>(i)].search.candidates) {
        const double m =
            mismatch(guess, poses[static_cast<std::size_t>(i)].camera, l, board, 5 * kDeg, 0.08);
        if (m >= 0 && (best_here < 0 || m < best_here)) best_here = m;
      }
      if (best_here >= 0) {
        ++count;
        error += best_here;
      }
    }
    if (count > best_count || (count == best_count && error < best_error)) {
      best_count = count;
      best_error = error;
      best = guess;
    }
  }
  return best_count >= 3;
}

// The board returns' range noise: the spread of their distances along each beam to the
// LIDAR's own plane fit, from the median absolute distance, so that mixed returns at the
// board's outline and behind it (a one-sided tail in real clouds) neither inflate it nor,
// through a loss scaled by it, pull the plane towards them.
double range_sigma(const LidarBoard& l) {
  std::vector<double> along;
  along.reserve(l.points.size());
  for (const auto& p : l.points) {
    along.push_back(std::abs((l.normal.dot(p) - l.distance) / l.normal.dot(p.normalized())));
  }
  if (along.empty()) return 0.0;
  std::nth_element(along.begin(), along.begin() + static_cast<long>(along.size() / 2), along.end());
  return 1.4826 * along[along.size() / 2];
}

struct Refined {
  RigidTransform camera_lidar;
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  bool covariance_ok = false;
};

// The interval an edge return's beam and the next one span on the LIDAR's board plane (0 for
// hull vertices, which have no next beam).
double edge_interval(const LidarBoard& l, std::size_t k) {
  if (k >= l.edge_beyond.size()) return 0.0;
  auto on_plane = [&](const Eigen::Vector3d& dir) {
    return Eigen::Vector3d(dir * (l.distance / l.normal.dot(dir)));
  };
  return (on_plane(l.edges[k].normalized()) - on_plane(l.edge_beyond[k])).norm();
}

PointOnEdge edge_residual(const LidarBoard& l, std::size_t k, const BoardSpec& board,
                          double inv_sigma) {
  const Eigen::Vector2d centre = board.centre();
  const Eigen::Vector3d beyond =
      k < l.edge_beyond.size() ? l.edge_beyond[k] : Eigen::Vector3d::Zero();
  return PointOnEdge{l.edges[k],          beyond,   centre.x(), centre.y(), board.width_x() / 2,
                     board.width_y() / 2, inv_sigma};
}

// Signed distance (m) of an edge estimate from the board's outline under a solution.
double edge_distance(const PoseOutcome& pose, std::size_t k, const BoardSpec& board,
                     const RigidTransform& camera_lidar) {
  const Eigen::Quaterniond qe(camera_lidar.rotation);
  const double q[4] = {qe.w(), qe.x(), qe.y(), qe.z()};
  double d = 0;
  edge_residual(pose.lidar, k, board, 1.0)(q, camera_lidar.translation.data(),
                                           pose.camera.rvec.data(), pose.camera.tvec.data(), &d);
  return d;
}

// What blurs the scan lines' edges beyond their beam spacing, from the residuals of a fit:
// the mean squared edge distance less the spacing's own share (length^2 / 12).
double edge_extra_sigma(const std::vector<PoseOutcome*>& used, const BoardSpec& board,
                        const RigidTransform& camera_lidar) {
  double excess = 0;
  std::size_t n = 0;
  for (const auto* p : used) {
    for (std::size_t k = 0; k < p->lidar.edge_beyond.size(); ++k) {
      const double d = edge_distance(*p, k, board, camera_lidar);
      excess += d * d - std::pow(edge_interval(p->lidar, k), 2) / 12.0;
      ++n;
    }
  }
  return n > 0 ? std::sqrt(std::max(0.0, excess / static_cast<double>(n))) : 0.0;
}

// How far the hull vertices (clouds without scan lines) lie from the board's outline in a fit:
// their RMS distance, 0 when there are none. The outermost return of a dense cloud is inside
// the edge by about the local spacing, which a fixed sigma cannot know.
double hull_edge_sigma(const std::vector<PoseOutcome*>& used, const BoardSpec& board,
                       const RigidTransform& camera_lidar) {
  double sum = 0;
  std::size_t n = 0;
  for (const auto* p : used) {
    for (std::size_t k = p->lidar.edge_beyond.size(); k < p->lidar.edges.size(); ++k) {
      sum += std::pow(edge_distance(*p, k, board, camera_lidar), 2);
      ++n;
    }
  }
  return n > 0 ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
}

struct EdgeBlur {
  double extra_m = 0.0;  // scan lines' edges: blur beyond the beam spacing
  double hull_m = 0.0;   // hull vertices' sigma; 0: options.edge_sigma_m
};

Refined refine(std::vector<PoseOutcome*>& used, const CameraModel& camera, const BoardSpec& board,
               const RigidTransform& start, const ExtrinsicsOptions& options, EdgeBlur blur) {
  const Eigen::Quaterniond q0(start.rotation);
  double q[4] = {q0.w(), q0.x(), q0.y(), q0.z()};
  double t[3] = {start.translation.x(), start.translation.y(), start.translation.z()};
  std::vector<std::array<double, 6>> board_poses(used.size());
  ceres::Problem problem;
  const auto object = board_corners(board);
  for (std::size_t i = 0; i < used.size(); ++i) {
    auto& pose = *used[i];
    auto& bp = board_poses[i];
    for (int k = 0; k < 3; ++k) {
      bp[static_cast<std::size_t>(k)] = pose.camera.rvec[k];
      bp[static_cast<std::size_t>(k) + 3] = pose.camera.tvec[k];
    }
    const double sigma_px = std::max(pose.camera.sigma_px, 0.1);
    for (std::size_t j = 0; j < object.size(); ++j) {
      problem.AddResidualBlock(
          CornerResidual::create(camera, object[j], pose.camera.corners_px[j], sigma_px),
          new ceres::HuberLoss(3.0), bp.data(), bp.data() + 3);
    }
    const double sigma_range = std::max(range_sigma(pose.lidar), 0.005);
    for (const auto& p : pose.lidar.points) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PointOnPlane, 1, 4, 3, 3, 3>(
                                   new PointOnPlane{p, 1.0 / sigma_range}),
                               new ceres::HuberLoss(2.0), q, t, bp.data(), bp.data() + 3);
    }
    if (options.use_edges) {
      for (std::size_t k = 0; k < pose.lidar.edges.size(); ++k) {
        const double sigma =
            k < pose.lidar.edge_beyond.size()
                ? std::hypot(edge_interval(pose.lidar, k) / std::sqrt(12.0), blur.extra_m)
                : (blur.hull_m > 0 ? std::max(blur.hull_m, kMinHullEdgeSigma)
                                   : options.edge_sigma_m);
        problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<PointOnEdge, 1, 4, 3, 3, 3>(
                new PointOnEdge(edge_residual(pose.lidar, k, board, 1.0 / std::max(sigma, 1e-3)))),
            new ceres::HuberLoss(2.0), q, t, bp.data(), bp.data() + 3);
      }
    }
  }
  problem.SetManifold(q, new ceres::AutoDiffManifold<LeftRotationVector, 4, 3>);
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_SCHUR;
  solver.max_num_iterations = 100;
  solver.num_threads = 2;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);

  Refined out;
  const Eigen::Quaterniond qr(q[0], q[1], q[2], q[3]);
  out.camera_lidar.rotation = qr.normalized().toRotationMatrix();
  out.camera_lidar.translation = Eigen::Vector3d(t[0], t[1], t[2]);
  for (std::size_t i = 0; i < used.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      used[i]->camera.rvec[k] = board_poses[i][static_cast<std::size_t>(k)];
      used[i]->camera.tvec[k] = board_poses[i][static_cast<std::size_t>(k) + 3];
    }
    used[i]->camera.update_derived(board);
  }
  // Sparse QR follows the Jacobian's structure (each residual touches the transform and one
  // board pose) and costs a small fraction of a dense SVD over tens of thousands of residuals;
  // the SVD, which also copes with a rank-deficient Jacobian, is the fallback.
  const std::vector<std::pair<const double*, const double*>> blocks = {{q, q}, {q, t}, {t, t}};
  for (const auto algorithm : {ceres::SPARSE_QR, ceres::DENSE_SVD}) {
    ceres::Covariance::Options cov_options;
    cov_options.algorithm_type = algorithm;
    cov_options.null_space_rank = -1;
    ceres::Covariance covariance(cov_options);
    double m[36];
    if (!covariance.Compute(blocks, &problem) ||
        !covariance.GetCovarianceMatrixInTangentSpace({q, t}, m)) {
      continue;
    }
    out.covariance = Eigen::Map<Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(m);
    // Noise levels are estimated per pose; scale by the fit's own reduced chi-square so a
    // misjudged noise level does not make the reported 1-sigma optimistic.
    const double dof = static_cast<double>(summary.num_residuals_reduced) -
                       static_cast<double>(summary.num_effective_parameters_reduced);
    const double chi2 = dof > 0 ? 2.0 * summary.final_cost / dof : 1.0;
    out.covariance *= std::max(chi2, 1.0);
    out.covariance_ok = true;
    break;
  }
  return out;
}

void fill_residuals(PoseOutcome& pose, const CameraModel& camera, const BoardSpec& board,
                    const RigidTransform& camera_lidar) {
  const Eigen::Matrix3d rb = pose.camera.rotation();
  double sum = 0, sum_sq = 0;
  for (const auto& p : pose.lidar.points) {
    const Eigen::Vector3d b = rb.transpose() * (camera_lidar * p - pose.camera.tvec);
    sum += b.z();
    sum_sq += b.z() * b.z();
  }
  const double n = static_cast<double>(std::max<std::size_t>(pose.lidar.points.size(), 1));
  pose.plane_mean_m = sum / n;
  pose.plane_rms_m = std::sqrt(sum_sq / n);
  double edge_sq = 0;
  for (std::size_t k = 0; k < pose.lidar.edges.size(); ++k) {
    edge_sq += std::pow(edge_distance(pose, k, board, camera_lidar), 2);
  }
  pose.edge_rms_m = pose.lidar.edges.empty()
                        ? 0.0
                        : std::sqrt(edge_sq / static_cast<double>(pose.lidar.edges.size()));
  pose.corner_rms_px =
      reprojection_rms(camera, board, pose.camera.corners_px, pose.camera.rvec, pose.camera.tvec);
}

// Degenerate pose sets: normals within a narrow cone, one distance only.
std::vector<std::string> observability(const std::vector<PoseOutcome*>& used) {
  std::vector<std::string> warnings;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double d_min = 1e9, d_max = 0;
  for (const auto* p : used) {
    scatter += p->camera.normal * p->camera.normal.transpose();
    mean += p->camera.normal;
    d_min = std::min(d_min, p->camera.distance);
    d_max = std::max(d_max, p->camera.distance);
  }
  scatter /= static_cast<double>(used.size());
  mean.normalize();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  const Eigen::Vector3d values = eig.eigenvalues();
  // The spread of the normals about their mean in the two directions across it.
  const double spread_deg = std::asin(std::sqrt(std::clamp(values(0), 0.0, 1.0))) / kDeg;
  if (spread_deg < 5.0) {
    const Eigen::Vector3d missing = eig.eigenvectors().col(0);
    const Eigen::Vector3d axis = mean.cross(missing).normalized();
    const bool about_vertical = std::abs(axis.y()) > std::abs(axis.x());
    warnings.push_back(fmt::format(
        "the board normals stay within {:.1f} deg in one direction: add poses with the board "
        "turned about the camera's {} axis (tilt it {} by 20-40 deg)",
        spread_deg, about_vertical ? "vertical" : "horizontal",
        about_vertical ? "left and right" : "forward and back"));
  }
  if (d_max - d_min < 0.5) {
    warnings.push_back(fmt::format(
        "all boards are at {:.1f}-{:.1f} m: add a nearer and a farther pose", d_min, d_max));
  }
  return warnings;
}

Eigen::Matrix<double, 6, 6> invert_covariance(const RigidTransform& camera_lidar,
                                              const Eigen::Matrix<double, 6, 6>& cov) {
  // T_lidar_camera = (R^T, -R^T t). With R' = exp(d) R and t' = t + dt:
  //   rotation error of R^T about the LIDAR axes: -R^T d;
  //   t_lc' ~ t_lc - R^T [t]x d - R^T dt.
  const Eigen::Matrix3d rt = camera_lidar.rotation.transpose();
  Eigen::Matrix<double, 6, 6> j = Eigen::Matrix<double, 6, 6>::Zero();
  j.topLeftCorner<3, 3>() = -rt;
  j.bottomLeftCorner<3, 3>() = -rt * skew(camera_lidar.translation);
  j.bottomRightCorner<3, 3>() = -rt;
  return j * cov * j.transpose();
}

}  // namespace

Eigen::Matrix4d RigidTransform::matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = rotation;
  m.topRightCorner<3, 1>() = translation;
  return m;
}

Eigen::Vector3d ExtrinsicsResult::sigma_rotation_deg() const {
  return covariance.diagonal().head<3>().cwiseMax(0.0).cwiseSqrt() / kDeg;
}
Eigen::Vector3d ExtrinsicsResult::sigma_translation_mm() const {
  return covariance.diagonal().tail<3>().cwiseMax(0.0).cwiseSqrt() * 1e3;
}

bool planes_closed_form(const std::vector<PlanePair>& planes, RigidTransform& out) {
  if (planes.size() < 3) return false;
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  Eigen::MatrixXd a(planes.size(), 3);
  Eigen::VectorXd b(planes.size());
  for (std::size_t i = 0; i < planes.size(); ++i) {
    h += planes[i].lidar_normal * planes[i].camera_normal.transpose();
    a.row(static_cast<Eigen::Index>(i)) = planes[i].camera_normal.transpose();
    b(static_cast<Eigen::Index>(i)) = planes[i].camera_distance - planes[i].lidar_distance;
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d s = svd.singularValues();
  if (s(2) < 1e-3 * s(0) && s(1) < 0.02 * s(0)) return false;
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() > 0 ? 1.0 : -1.0;
  out.rotation = svd.matrixV() * d * svd.matrixU().transpose();
  const Eigen::JacobiSVD<Eigen::MatrixXd> ls(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  if (ls.singularValues()(2) < 1e-3 * ls.singularValues()(0)) return false;
  out.translation = ls.solve(b);
  return true;
}

ExtrinsicsResult calibrate_extrinsics(std::vector<PoseInput>& poses, const CameraModel& camera,
                                      const BoardSpec& board, const ExtrinsicsOptions& options) {
  ExtrinsicsResult result;
  result.poses.resize(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    result.poses[i].name = poses[i].name;
    result.poses[i].camera = poses[i].camera;
    if (!poses[i].skipped.empty()) result.poses[i].reason = poses[i].skipped;
  }
  RigidTransform guess;
  if (!match_boards(poses, board, options, guess)) {
    std::string reasons;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const auto& p = poses[i];
      std::string why = p.skipped;
      if (why.empty() && p.search.candidates.empty()) {
        why = fmt::format("no board-like segment in the cloud ({} segments tried)",
                          p.search.segments);
      }
      if (why.empty()) why = fmt::format("{} board-like segments", p.search.candidates.size());
      reasons += fmt::format("\n  {}: {}", p.name, why);
    }
    throw InputError(fmt::format(
        "extrinsics: the board could not be matched between camera and LIDAR in at least 3 "
        "poses{}",
        reasons));
  }
  // Carry every camera board into the LIDAR frame, take the segment that agrees or search
  // where the camera says the board is; then solve again with everything matched.
  for (int round = 0; round < 2; ++round) {
    const RigidTransform lidar_camera = guess.inverse();
    std::vector<PlanePair> planes;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      auto& out = result.poses[i];
      out.used = false;
      if (!poses[i].skipped.empty()) continue;
      const auto& cam = poses[i].camera;
      const LidarBoard* best = nullptr;
      double best_m = -1;
      for (const auto& l : poses[i].search.candidates) {
        const double m = mismatch(guess, cam, l, board, 5 * kDeg, 0.08);
        if (m >= 0 && (best_m < 0 || m < best_m)) {
          best_m = m;
          best = &l;
        }
      }
      if (best) {
        out.lidar = *best;
      } else {
        std::array<Eigen::Vector3d, 4> predicted;
        for (std::size_t k = 0; k < 4; ++k) predicted[k] = lidar_camera * cam.outline[k];
        std::string why;
        out.lidar = find_board_near(poses[i].cloud, board, predicted, options.search, why);
        if (out.lidar.points.empty()) {
          out.reason = "board not found in the cloud: " + why;
          continue;
        }
      }
      out.how = out.lidar.how;
      out.used = true;
      out.reason.clear();
      planes.push_back(pair_of(cam, out.lidar));
    }
    RigidTransform better;
    if (planes_closed_form(planes, better)) guess = better;
  }

  std::vector<PoseOutcome*> used;
  for (auto& p : result.poses) {
    if (p.used) used.push_back(&p);
  }
  if (static_cast<int>(used.size()) < options.min_poses) {
    std::string reasons;
    for (const auto& p : result.poses) {
      if (!p.used) reasons += fmt::format("\n  {}: {}", p.name, p.reason);
    }
    throw InputError(fmt::format("extrinsics: {} usable poses, at least {} needed{}", used.size(),
                                 options.min_poses, reasons));
  }
  std::vector<LidarBoard*> boards;
  for (auto* p : used) boards.push_back(&p->lidar);
  result.range_walk = correct_range_walk(boards);
  Refined refined = refine(used, camera, board, guess, options, {});
  // One round of dropping poses whose board does not fit the others (a wrong segment, a board
  // that moved between image and cloud).
  for (auto* p : used) fill_residuals(*p, camera, board, refined.camera_lidar);
  std::vector<double> rms;
  for (const auto* p : used) rms.push_back(std::hypot(p->plane_rms_m, p->plane_mean_m));
  std::vector<double> sorted = rms;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[sorted.size() / 2];
  std::vector<PoseOutcome*> kept;
  for (std::size_t i = 0; i < used.size(); ++i) {
    if (rms[i] > 3.0 * median && rms[i] > 0.02) {
      used[i]->used = false;
      used[i]->reason =
          fmt::format("outlier: board {:.0f} mm off the fitted plane (median {:.0f} mm)",
                      rms[i] * 1e3, median * 1e3);
    } else {
      kept.push_back(used[i]);
    }
  }
  if (kept.size() != used.size() && static_cast<int>(kept.size()) >= options.min_poses) {
    used = kept;
  }
  // Solve again without the outliers and with the edges' blur beyond their beam spacing (and
  // the hull vertices' spread), as the first solution's edge residuals show it.
  EdgeBlur blur;
  if (options.use_edges) {
    blur.extra_m = edge_extra_sigma(used, board, refined.camera_lidar);
    blur.hull_m = hull_edge_sigma(used, board, refined.camera_lidar);
  }
  refined = refine(used, camera, board, refined.camera_lidar, options, blur);
  result.camera_lidar = refined.camera_lidar;
  result.covariance = refined.covariance;
  result.covariance_lidar_camera = invert_covariance(refined.camera_lidar, refined.covariance);
  double corner_sum = 0;
  for (auto& p : result.poses) {
    if (!p.used) continue;
    fill_residuals(p, camera, board, result.camera_lidar);
    corner_sum += p.corner_rms_px;
    ++result.used;
    if (p.how == "segmented") ++result.segmented;
  }
  result.mean_corner_rms_px = corner_sum / result.used;
  result.warnings = observability(used);
  if (!refined.covariance_ok) result.warnings.push_back("the covariance could not be computed");
  const Eigen::Vector3d sr = result.sigma_rotation_deg();
  const Eigen::Vector3d st = result.sigma_translation_mm();
  if (sr.maxCoeff() > options.max_sigma_deg || st.maxCoeff() > options.max_sigma_mm) {
    result.warnings.push_back(
        fmt::format("uncertain: 1-sigma {:.2f} deg / {:.1f} mm exceeds {:.2f} deg / {:.1f} mm",
                    sr.maxCoeff(), st.maxCoeff(), options.max_sigma_deg, options.max_sigma_mm));
  }
  if (result.mean_corner_rms_px > options.max_corner_px) {
    result.warnings.push_back(fmt::format(
        "the board corners reproject with {:.2f} px on average, more than {:.2f} px: check the "
        "intrinsics",
        result.mean_corner_rms_px, options.max_corner_px));
  }
  double worst_offset_mm = 0;
  for (const auto& p : result.poses) {
    if (!p.used) continue;
    const double offset_mm = std::abs(p.plane_mean_m) * 1e3;
    worst_offset_mm = std::max(worst_offset_mm, offset_mm);
    if (offset_mm > options.max_plane_offset_mm) {
      result.warnings.push_back(fmt::format(
          "{}: the LIDAR's board lies {:.0f} mm off the camera's board plane (bound {:.0f} mm): "
          "did the board move between image and cloud?",
          p.name, offset_mm, options.max_plane_offset_mm));
    }
  }
  result.trustworthy = result.warnings.empty();
  result.trust =
      result.trustworthy
          ? fmt::format(
                "trustworthy: {} poses, 1-sigma {:.2f} deg / {:.1f} mm (bounds {:.2f} deg / "
                "{:.1f} mm), corners {:.2f} px (bound {:.2f}), boards at most {:.1f} mm off the "
                "camera's planes (bound {:.0f}), no observability warning",
                result.used, sr.maxCoeff(), st.maxCoeff(), options.max_sigma_deg,
                options.max_sigma_mm, result.mean_corner_rms_px, options.max_corner_px,
                worst_offset_mm, options.max_plane_offset_mm)
          : fmt::format("NOT TRUSTWORTHY: {} warning{} above", result.warnings.size(),
                        result.warnings.size() == 1 ? "" : "s");
  return result;
}

std::vector<PoseOutcome> score_extrinsics(std::vector<PoseInput>& poses, const CameraModel& camera,
                                          const BoardSpec& board,
                                          const RigidTransform& camera_lidar,
                                          const ExtrinsicsOptions& options) {
  std::vector<PoseOutcome> out(poses.size());
  const RigidTransform lidar_camera = camera_lidar.inverse();
  for (std::size_t i = 0; i < poses.size(); ++i) {
    out[i].name = poses[i].name;
    out[i].camera = poses[i].camera;
    if (!poses[i].skipped.empty()) {
      out[i].reason = poses[i].skipped;
      continue;
    }
    std::array<Eigen::Vector3d, 4> predicted;
    for (std::size_t k = 0; k < 4; ++k) predicted[k] = lidar_camera * poses[i].camera.outline[k];
    std::string why;
    out[i].lidar = find_board_near(poses[i].cloud, board, predicted, options.search, why);
    if (out[i].lidar.points.empty()) {
      out[i].reason = "board not found where the calibration puts it: " + why;
      continue;
    }
    out[i].used = true;
    out[i].how = "guided";
    fill_residuals(out[i], camera, board, camera_lidar);
  }
  return out;
}

}  // namespace zeus::calibration
