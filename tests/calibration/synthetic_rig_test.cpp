// A synthetic rig with known truth: a pinhole camera and a spinning LIDAR (VLP-16's beam
// layout, or HDL-64E's from a real unit's calibration file through the hal/lidar reader) see a
// board in 20 poses inside a room; range noise 2 cm along each beam, corner noise 0.5 px, and
// beams with a footprint, so that at the board's outline they give the mixed returns real
// clouds show there (weak echoes reading up to 15 cm long). The whole pipeline runs on it:
// board search in the full cloud, matching, closed form, Ceres.
//
// Median over 20 seeds: VLP-16 0.036 deg / 1.8 mm, HDL-64E 0.017 deg / 0.9 mm; |error| <= the
// reported 1-sigma in 85.8% and 90.8% of the components (68% for a Gaussian: the sigma is
// conservative, being scaled up by the reduced chi-square and the edges' extra blur). Other
// rigs with the same defaults: 128 beams + fisheye + another board 0.032 deg / 1.6 mm (75%), a
// dense scanner without rings 0.052 deg / 2.3 mm (65%).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <filesystem>
#include <random>

#include "zeus/calibration/extrinsics.hpp"
#include "zeus/calibration/result_io.hpp"
#include "zeus/lidar/calibration.hpp"

namespace zc = zeus::calibration;

namespace {

constexpr double kDeg = M_PI / 180.0;

struct Beam {
  double elevation;
  double azimuth_offset;
};

std::vector<Beam> vlp16() {
  std::vector<Beam> beams;
  for (int i = 0; i < 16; ++i) beams.push_back({(-15.0 + 2.0 * i) * kDeg, 0.0});
  return beams;
}

std::vector<Beam> hdl64e() {
  const auto cal = zeus::lidar::load_calibration(std::filesystem::path(ZEUS_SHARED_DATA) /
                                                 "velodyne/calibration/64e_utexas.yaml");
  std::vector<Beam> beams;
  for (const auto& l : cal.lasers) beams.push_back({l.vert_correction_rad, l.rot_correction_rad});
  return beams;
}

zc::CameraModel camera() {
  zc::CameraModel c;
  c.width = 1600;
  c.height = 1200;
  c.fx = 1000;
  c.fy = 1002;
  c.cx = 805;
  c.cy = 598;
  c.distortion = {-0.05, 0.01, 0.0005, -0.0003, 0.0};
  return c;
}

struct Rig {
  zc::RigidTransform truth;  // T_camera_lidar
  std::vector<zc::PoseInput> poses;
};

// Nearest hit of a ray from the LIDAR origin with the room around the board.
double cast_room(const Eigen::Vector3d& dir) {
  double best = 1e9;
  auto plane = [&](const Eigen::Vector3d& n, double d) {
    const double den = n.dot(dir);
    if (std::abs(den) < 1e-9) return;
    const double s = d / den;
    if (s > 0.3 && s < best) best = s;
  };
  plane({0, 0, 1}, -1.6);  // floor
  plane({0, 0, 1}, 3.0);   // ceiling
  plane({1, 0, 0}, 12.0);
  plane({1, 0, 0}, -12.0);
  plane({0, 1, 0}, 9.0);
  plane({0, 1, 0}, -9.0);
  return best;
}

// Where a ray crosses the board's plane: its range (1e9 if it does not), and whether the
// crossing lies on the board.
struct BoardHit {
  double range = 1e9;
  bool on_board = false;
  double from_outline = 1e9;  // distance from the outline in the plane (m), outside positive
};

BoardHit cast_board(const Eigen::Vector3d& dir, const std::array<Eigen::Vector3d, 4>& board) {
  const Eigen::Vector3d ex = board[1] - board[0], ey = board[3] - board[0];
  const Eigen::Vector3d n = ex.cross(ey).normalized();
  const double den = n.dot(dir);
  BoardHit hit;
  if (std::abs(den) < 1e-9) return hit;
  const double s = n.dot(board[0]) / den;
  if (s <= 0.3) return hit;
  const Eigen::Vector3d q = s * dir - board[0];
  const double u = q.dot(ex) / ex.squaredNorm(), v = q.dot(ey) / ey.squaredNorm();
  hit.range = s;
  hit.on_board = u >= 0 && u <= 1 && v >= 0 && v <= 1;
  const double lx = ex.norm(), ly = ey.norm();
  hit.from_outline = std::max({-u * lx, (u - 1) * lx, -v * ly, (v - 1) * ly});
  return hit;
}

struct Noise {
  double range_m = 0.02;
  double pixel = 0.5;
  // The beam's footprint (full angular width across and along the scan line). A footprint
  // straddling the board's edge gives a mixed return: a weak echo that reads long, behind the
  // board by up to 15 cm as less of the footprint is on it, as real clouds show at a board's
  // outline (a quarter of the footprint or less on the board returns the background). 0 for
  // ideal thin beams.
  double footprint_azimuth = 0.0;
  double footprint_elevation = 0.0;
};

// The range a beam returns: the nearest surface, or, where its footprint straddles the
// board's outline, the mixed return described above.
double beam_range(double azimuth, double elevation, const std::array<Eigen::Vector3d, 4>& board,
                  const Noise& noise) {
  auto direction = [](double a, double e) {
    return Eigen::Vector3d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
  };
  const Eigen::Vector3d dir = direction(azimuth, elevation);
  const double room = cast_room(dir);
  const BoardHit centre = cast_board(dir, board);
  // Only beams near the outline can straddle it (the margin allows for a slanted board).
  const double reach =
      3.0 * centre.range * std::max(noise.footprint_azimuth, noise.footprint_elevation);
  if (noise.footprint_azimuth <= 0 || centre.range > room ||
      std::abs(centre.from_outline) > reach) {
    return centre.on_board && centre.range < room ? centre.range : room;
  }
  int on = 0, total = 0;
  for (int i = -3; i <= 3; ++i) {
    for (int j = -3; j <= 3; ++j) {
      if (i * i + j * j > 9) continue;
      ++total;
      const Eigen::Vector3d sub = direction(azimuth + i / 6.0 * noise.footprint_azimuth,
                                            elevation + j / 6.0 * noise.footprint_elevation);
      const BoardHit h = cast_board(sub, board);
      if (h.on_board && h.range < cast_room(sub)) ++on;
    }
  }
  const double share = static_cast<double>(on) / total;
  if (share <= 0.25) return room;
  return centre.range + 0.15 * std::pow((1.0 - share) / 0.75, 2);
}

const zc::BoardSpec kDefaultBoard{8, 6, 0.08, 0.9, 0.7, 0.01, 0.0};

struct RigSetup {
  std::vector<Beam> beams;  // a spinning LIDAR's beams, each swept at azimuth_step...
  double azimuth_step = 0.0;
  // ...or a scanner without scan lines (no ring field): this many directions per cloud, drawn
  // uniformly in azimuth +-70 deg and elevation +-fov_elevation, new ones for every cloud (a
  // non-repetitive pattern integrated over a frame, as solid-state scanners give).
  std::size_t random_directions = 0;
  double fov_elevation = 0.0;
  Noise noise;
  std::size_t poses = 20;
  bool use_edges = true;
  zc::BoardSpec board = kDefaultBoard;
  zc::CameraModel cam = camera();
};

// Footprints: the beam's divergence plus its exit aperture at a few metres, about 1.5 azimuth
// steps across the scan line, so that one or two returns at each end of a line are mixed.
RigSetup rig_setup(std::vector<Beam> beams, double azimuth_step, double footprint_azimuth,
                   double footprint_elevation) {
  RigSetup s;
  s.beams = std::move(beams);
  s.azimuth_step = azimuth_step;
  s.noise.footprint_azimuth = footprint_azimuth;
  s.noise.footprint_elevation = footprint_elevation;
  return s;
}

Rig make_rig(unsigned seed, const RigSetup& setup) {
  const auto& beams = setup.beams;
  const auto& board = setup.board;
  const auto& cam = setup.cam;
  const double azimuth_step = setup.azimuth_step;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  // A zero sigma is valid for std::normal_distribution only as a limit: scale unit noise.
  std::normal_distribution<double> unit(0.0, 1.0);
  auto range_noise = [&](std::mt19937& g) { return setup.noise.range_m * unit(g); };
  auto pixel_noise = [&](std::mt19937& g) { return setup.noise.pixel * unit(g); };
  Rig rig;
  // LIDAR x forward, z up; camera z forward, y down; mounted 25 cm below and 12 cm aside.
  Eigen::Matrix3d base;
  base << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  rig.truth.rotation = base * zc::rotation_of_rpy(2.0 * kDeg * uni(rng), 2.0 * kDeg * uni(rng),
                                                  3.0 * kDeg * uni(rng));
  rig.truth.translation =
      Eigen::Vector3d(0.12, -0.25, -0.08) + 0.05 * Eigen::Vector3d(uni(rng), uni(rng), uni(rng));
  const zc::RigidTransform lidar_camera = rig.truth.inverse();
  const auto object = zc::board_corners(board);
  while (rig.poses.size() < setup.poses) {
    const double z = 2.0 + 3.0 * (uni(rng) + 1) / 2;
    const Eigen::Vector3d t(0.3 * z * uni(rng), 0.2 * z * uni(rng), z);
    const Eigen::Matrix3d r = (Eigen::AngleAxisd(35 * kDeg * uni(rng), Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(35 * kDeg * uni(rng), Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(30 * kDeg * uni(rng), Eigen::Vector3d::UnitZ()))
                                  .toRotationMatrix();
    const Eigen::Vector2d c = board.centre();
    const Eigen::Vector3d origin = t - r * Eigen::Vector3d(c.x(), c.y(), 0);
    std::vector<cv::Point2d> corners;
    bool inside = true;
    for (const auto& o : object) {
      Eigen::Vector2d px;
      const Eigen::Vector3d p = r * Eigen::Vector3d(o.x, o.y, o.z) + origin;
      if (!cam.project(p, px) || px.x() < 20 || px.y() < 20 || px.x() > cam.width - 20 ||
          px.y() > cam.height - 20) {
        inside = false;
        break;
      }
      corners.emplace_back(px.x() + pixel_noise(rng), px.y() + pixel_noise(rng));
    }
    if (!inside) continue;
    zc::PoseInput pose;
    pose.name = "pose" + std::to_string(rig.poses.size() + 1);
    std::string why;
    auto cb = zc::estimate_camera_board(cam, board, corners, why);
    if (!cb) continue;
    pose.camera = *cb;
    pose.camera_ok = true;
    std::array<Eigen::Vector3d, 4> outline;
    const auto o = board.outline();
    for (std::size_t k = 0; k < 4; ++k) outline[k] = lidar_camera * (r * o[k] + origin);
    // Like the camera, the LIDAR must see the whole board: HDL-64E's beams span +2 to -25 deg,
    // so a board above the sensor would be cut to a sliver.
    double low = -setup.fov_elevation, high = setup.fov_elevation;
    if (setup.random_directions == 0) {
      const auto [lowest, highest] = std::minmax_element(
          beams.begin(), beams.end(),
          [](const Beam& a, const Beam& b) { return a.elevation < b.elevation; });
      low = lowest->elevation;
      high = highest->elevation;
    }
    bool seen = true;
    for (const auto& corner : outline) {
      const double elevation = std::atan2(corner.z(), corner.head<2>().norm());
      if (elevation < low || elevation > high ||
          std::abs(std::atan2(corner.y(), corner.x())) > 65 * kDeg) {
        seen = false;
      }
    }
    if (!seen) continue;
    auto cast = [&](double a, double e) {
      const double s = beam_range(a, e, outline, setup.noise);
      if (s > 100) return false;
      const Eigen::Vector3d dir(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
      pose.cloud.points.push_back((s + range_noise(rng)) * dir);
      return true;
    };
    for (std::size_t b = 0; b < beams.size(); ++b) {
      for (double az = -70 * kDeg; az <= 70 * kDeg; az += azimuth_step) {
        if (cast(az + beams[b].azimuth_offset, beams[b].elevation))
          pose.cloud.ring.push_back(static_cast<std::uint16_t>(b));
      }
    }
    for (std::size_t i = 0; i < setup.random_directions; ++i) {
      // Uniform over the sphere's band: elevation through its sine.
      const double e = std::asin(std::sin(setup.fov_elevation) * uni(rng));
      cast(70 * kDeg * uni(rng), e);
    }
    rig.poses.push_back(std::move(pose));
  }
  return rig;
}

struct Outcome {
  double rotation_deg, translation_mm;
  int within_sigma, components;
};

Outcome run(unsigned seed, const RigSetup& setup) {
  const auto& board = setup.board;
  const auto& cam = setup.cam;
  Rig rig = make_rig(seed, setup);
  zc::ExtrinsicsOptions options;
  options.use_edges = setup.use_edges;
  for (auto& p : rig.poses) p.search = zc::find_board_candidates(p.cloud, board, options.search);
  const auto result = zc::calibrate_extrinsics(rig.poses, cam, board, options);
  std::string unused;
  for (const auto& p : result.poses) {
    if (!p.used) unused += "\n  " + p.name + ": " + p.reason;
  }
  EXPECT_GE(result.used, static_cast<int>(setup.poses) - 2) << "seed " << seed << unused;
  // Errors in the reported parameterisation: left rotation vector about the camera axes and
  // t_camera_lidar, so each can be compared with its 1-sigma.
  const Eigen::AngleAxisd err(result.camera_lidar.rotation * rig.truth.rotation.transpose());
  const Eigen::Vector3d rot_err = err.angle() * err.axis();
  const Eigen::Vector3d t_err = result.camera_lidar.translation - rig.truth.translation;
  Outcome out{err.angle() / kDeg, t_err.norm() * 1e3, 0, 6};
  for (int i = 0; i < 3; ++i) {
    if (std::abs(rot_err(i)) <= std::sqrt(result.covariance(i, i))) ++out.within_sigma;
    if (std::abs(t_err(i)) <= std::sqrt(result.covariance(3 + i, 3 + i))) ++out.within_sigma;
  }
  return out;
}

void check_seeds(const RigSetup& setup, int seeds) {
  std::vector<double> rot, trans;
  int within = 0, total = 0;
  for (int s = 1; s <= seeds; ++s) {
    const auto o = run(static_cast<unsigned>(s), setup);
    rot.push_back(o.rotation_deg);
    trans.push_back(o.translation_mm);
    within += o.within_sigma;
    total += o.components;
  }
  std::sort(rot.begin(), rot.end());
  std::sort(trans.begin(), trans.end());
  const double share = static_cast<double>(within) / total;
  std::cout << seeds << " seeds: median rotation error " << rot[rot.size() / 2]
            << " deg, median translation error " << trans[trans.size() / 2]
            << " mm; |error| <= 1 sigma in " << share * 100
            << "% of the components (68% expected)\n";
  EXPECT_LE(rot[rot.size() / 2], 0.1);
  EXPECT_LE(trans[trans.size() / 2], 5.0);
  // An honest 1-sigma covers about 68%; far below, it is optimistic, near 100% useless.
  EXPECT_GT(share, 0.5);
  EXPECT_LT(share, 0.95);
}

}  // namespace

// Without noise the generator and the model must agree exactly: planes and corners alone give
// the truth to rounding. The edges add the scan lines' quantisation (the edge is somewhere
// between two beams), which is noise of its own and must stay far below the targets.
TEST(SyntheticRig, NoiseFreeIsExact) {
  RigSetup setup = rig_setup(vlp16(), 0.2 * kDeg, 0.3 * kDeg, 0.15 * kDeg);
  setup.noise = {0.0, 0.0, 0.0, 0.0};
  setup.poses = 8;
  setup.use_edges = false;
  const auto planes_only = run(1, setup);
  EXPECT_LT(planes_only.rotation_deg, 1e-6);
  EXPECT_LT(planes_only.translation_mm, 1e-6);
  setup.use_edges = true;
  const auto with_edges = run(1, setup);
  EXPECT_LT(with_edges.rotation_deg, 0.05);
  EXPECT_LT(with_edges.translation_mm, 2.5);
}

TEST(SyntheticRig, Vlp16OneSeed) {
  const auto o = run(7, rig_setup(vlp16(), 0.2 * kDeg, 0.3 * kDeg, 0.15 * kDeg));
  EXPECT_LE(o.rotation_deg, 0.1);
  EXPECT_LE(o.translation_mm, 5.0);
}

// Median over 20 seeds (see docs/calibration.md for the figures and what was wrong before).
TEST(SyntheticRig, Vlp16TwentySeeds) {
  check_seeds(rig_setup(vlp16(), 0.2 * kDeg, 0.3 * kDeg, 0.15 * kDeg), 20);
}

TEST(SyntheticRig, Hdl64eTwentySeeds) {
  if (!std::filesystem::exists(std::filesystem::path(ZEUS_SHARED_DATA) /
                               "velodyne/calibration/64e_utexas.yaml")) {
    GTEST_SKIP() << "HDL-64E calibration file absent under " << ZEUS_SHARED_DATA;
  }
  check_seeds(rig_setup(hdl64e(), 0.17 * kDeg, 0.25 * kDeg, 0.12 * kDeg), 20);
}

// Not tuned to one rig: other LIDARs, another camera model and another board go through the same
// code with the same defaults and meet the same targets.
namespace {

// Beams spread evenly over a vertical field of view, as Ouster's OS sensors are.
std::vector<Beam> uniform_beams(int count, double fov_deg) {
  std::vector<Beam> beams;
  for (int i = 0; i < count; ++i)
    beams.push_back({(-fov_deg / 2 + fov_deg * i / (count - 1)) * kDeg, 0.0});
  return beams;
}

zc::CameraModel fisheye_camera() {
  zc::CameraModel c;
  c.width = 1920;
  c.height = 1208;
  c.model = zc::DistortionModel::equidistant;
  c.fx = 1100;
  c.fy = 1101;
  c.cx = 958;
  c.cy = 606;
  c.distortion = {-0.04, -0.02, 0.01, -0.003};
  return c;
}

}  // namespace

// 128 beams over 45 deg at 1024 columns (0.35 deg steps both ways), a fisheye camera and a
// 9x6-corner board of 60 mm squares on a 700x500 mm board whose pattern sits 1 cm off centre.
TEST(SyntheticRig, OtherRig128BeamsFisheyeAndAnotherBoard) {
  RigSetup setup =
      rig_setup(uniform_beams(128, 45.0), 360.0 / 1024 * kDeg, 0.5 * kDeg, 0.18 * kDeg);
  setup.cam = fisheye_camera();
  setup.board = zc::BoardSpec{9, 6, 0.06, 0.7, 0.5, 0.0, 0.01};
  check_seeds(setup, 20);
}

// A dense scanner without scan lines or a ring field: 100 000 directions per cloud, new ones
// each time, over 140 x 70 deg (a solid-state scanner integrating its non-repetitive pattern).
TEST(SyntheticRig, OtherRigDenseScannerWithoutRings) {
  RigSetup setup;
  setup.random_directions = 100000;
  setup.fov_elevation = 35.0 * kDeg;
  setup.noise.footprint_azimuth = 0.2 * kDeg;
  setup.noise.footprint_elevation = 0.2 * kDeg;
  check_seeds(setup, 20);
}
