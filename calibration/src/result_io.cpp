#include "zeus/calibration/result_io.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <fstream>
#include <sstream>

#include "yaml_lists.hpp"
#include "zeus/calibration/error.hpp"

namespace zeus::calibration {
namespace {

// ACFR's CSV is told from a result file by its header.
bool is_acfr_csv(const std::string& text) {
  return text.rfind("roll,pitch,yaw,x,y,z", 0) == 0;
}

std::string matrix_yaml(const Eigen::Matrix4d& m, const char* indent) {
  std::string out;
  for (int r = 0; r < 4; ++r) {
    // 12 decimals: far below any calibration's accuracy, but zeusd's transform read from this
    // file then equals the fit's to 1e-9.
    out += fmt::format("{}- [{:.12f}, {:.12f}, {:.12f}, {:.12f}]\n", indent, m(r, 0), m(r, 1),
                       m(r, 2), m(r, 3));
  }
  return out;
}

std::string frames_block(const SensorFrames& frames) {
  if (!frames.known()) return "";
  return fmt::format(
      "# The frame_id of zeusd's camera and LIDAR drivers: zeusd's `transforms:` entry with\n"
      "# `from:` this file picks T_camera_lidar or T_lidar_camera by them.\n"
      "camera_frame: {}\nlidar_frame: {}\n",
      frames.camera, frames.lidar);
}

std::string transform_block(const RigidTransform& cl, const SensorFrames& frames) {
  const RigidTransform lc = cl.inverse();
  const Eigen::Quaterniond q_cl(cl.rotation), q_lc(lc.rotation);
  const Eigen::Vector3d rpy_cl = rpy_of(cl.rotation), rpy_lc = rpy_of(lc.rotation);
  std::string out = frames_block(frames);
  out += "# p_camera = T_camera_lidar * p_lidar (metres); T_lidar_camera is its inverse.\n";
  out += "T_camera_lidar:\n" + matrix_yaml(cl.matrix(), "  ");
  out += "T_lidar_camera:\n" + matrix_yaml(lc.matrix(), "  ");
  out += fmt::format("translation_camera_lidar_m: [{:.6f}, {:.6f}, {:.6f}]\n", cl.translation.x(),
                     cl.translation.y(), cl.translation.z());
  out += fmt::format("quaternion_camera_lidar_xyzw: [{:.9f}, {:.9f}, {:.9f}, {:.9f}]\n", q_cl.x(),
                     q_cl.y(), q_cl.z(), q_cl.w());
  out += "# roll, pitch, yaw in radians with R = Rz(yaw) * Ry(pitch) * Rx(roll)\n";
  out += fmt::format("rpy_camera_lidar_rad: [{:.9f}, {:.9f}, {:.9f}]\n", rpy_cl.x(), rpy_cl.y(),
                     rpy_cl.z());
  out += fmt::format("translation_lidar_camera_m: [{:.6f}, {:.6f}, {:.6f}]\n", lc.translation.x(),
                     lc.translation.y(), lc.translation.z());
  out += fmt::format("quaternion_lidar_camera_xyzw: [{:.9f}, {:.9f}, {:.9f}, {:.9f}]\n", q_lc.x(),
                     q_lc.y(), q_lc.z(), q_lc.w());
  out += fmt::format("rpy_lidar_camera_rad: [{:.9f}, {:.9f}, {:.9f}]\n", rpy_lc.x(), rpy_lc.y(),
                     rpy_lc.z());
  return out;
}

std::vector<double> numbers_in(const std::string& line, const std::string& source, int line_no) {
  std::vector<double> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    try {
      std::size_t used = 0;
      out.push_back(std::stod(cell, &used));
      if (cell.find_first_not_of(" \t\r", used) != std::string::npos)
        throw std::invalid_argument(cell);
    } catch (const std::exception&) {
      throw InputError(fmt::format("{}:{}: not a number ({})", source, line_no, cell));
    }
  }
  return out;
}

}  // namespace

Eigen::Vector3d rpy_of(const Eigen::Matrix3d& r) {
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  return {roll, pitch, yaw};
}

Eigen::Matrix3d rotation_of_rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

std::string acfr_csv(const RigidTransform& camera_lidar) {
  const RigidTransform lc = camera_lidar.inverse();
  const Eigen::Vector3d rpy = rpy_of(lc.rotation);
  return fmt::format("roll,pitch,yaw,x,y,z\n{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f}\n", rpy.x(),
                     rpy.y(), rpy.z(), lc.translation.x(), lc.translation.y(), lc.translation.z());
}

std::string transform_to_yaml(const RigidTransform& camera_lidar, const SensorFrames& frames) {
  return transform_block(camera_lidar, frames);
}

std::string result_to_yaml(const ExtrinsicsResult& r, const std::string& tool_version,
                           const SensorFrames& frames) {
  std::string out = fmt::format("# zeus-calib {} extrinsics\n", tool_version);
  out += transform_block(r.camera_lidar, frames);
  const Eigen::Vector3d sr = r.sigma_rotation_deg(), st = r.sigma_translation_mm();
  const Eigen::Vector3d st_lc =
      r.covariance_lidar_camera.diagonal().tail<3>().cwiseMax(0.0).cwiseSqrt() * 1e3;
  out += "# 1-sigma: rotation about the camera's x, y, z axes; translation of t_camera_lidar\n";
  out += "# and of t_lidar_camera (the camera's origin in LIDAR coordinates).\n";
  out += fmt::format(
      "sigma:\n  rotation_deg: [{:.4f}, {:.4f}, {:.4f}]\n  translation_camera_lidar_mm: [{:.2f}, "
      "{:.2f}, {:.2f}]\n  translation_lidar_camera_mm: [{:.2f}, {:.2f}, {:.2f}]\n",
      sr.x(), sr.y(), sr.z(), st.x(), st.y(), st.z(), st_lc.x(), st_lc.y(), st_lc.z());
  out += fmt::format("trustworthy: {}\n", r.trustworthy ? "true" : "false");
  out += fmt::format("trust: \"{}\"\n", r.trust);
  if (!r.range_walk.empty()) out += fmt::format("range_walk: \"{}\"\n", r.range_walk);
  out += "warnings:\n";
  if (r.warnings.empty()) out.pop_back(), out += " []\n";
  for (const auto& w : r.warnings) out += fmt::format("  - \"{}\"\n", w);
  out += fmt::format("poses_used: {}\nmean_corner_reprojection_px: {:.3f}\nposes:\n", r.used,
                     r.mean_corner_rms_px);
  for (const auto& p : r.poses) {
    if (p.used) {
      out += fmt::format(
          "  - {{name: {}, used: true, board: {}, lidar_points: {}, edge_points: {}, "
          "plane_rms_mm: {:.1f}, plane_mean_mm: {:.1f}, edge_rms_mm: {:.1f}, corner_rms_px: "
          "{:.3f}, distance_m: {:.2f}}}\n",
          p.name, p.how, p.lidar.points.size(), p.lidar.edges.size(), p.plane_rms_m * 1e3,
          p.plane_mean_m * 1e3, p.edge_rms_m * 1e3, p.corner_rms_px, p.camera.distance);
    } else {
      out += fmt::format("  - {{name: {}, used: false, reason: \"{}\"}}\n", p.name, p.reason);
    }
  }
  out += "# ACFR cam_lidar_calibration form (T_lidar_camera as roll,pitch,yaw,x,y,z):\n";
  out += "acfr_csv: |\n";
  std::stringstream csv(acfr_csv(r.camera_lidar));
  std::string line;
  while (std::getline(csv, line)) out += "  " + line + "\n";
  return out;
}

std::vector<AcfrRow> parse_acfr_rows(const std::string& text, const std::string& source) {
  std::stringstream in(text);
  std::string line;
  int line_no = 0;
  std::vector<AcfrRow> rows;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (line_no == 1) {
      if (!is_acfr_csv(line)) {
        throw InputError(fmt::format("{}:1: expected the header roll,pitch,yaw,x,y,z", source));
      }
      continue;
    }
    const auto v = numbers_in(line, source, line_no);
    if (v.size() != 6) {
      throw InputError(
          fmt::format("{}:{}: expected 6 numbers, found {}", source, line_no, v.size()));
    }
    AcfrRow row;
    std::copy(v.begin(), v.end(), row.begin());
    rows.push_back(row);
  }
  if (rows.empty()) throw InputError(fmt::format("{}: no rows after the header", source));
  return rows;
}

RigidTransform transform_of_acfr(const Eigen::Matrix<double, 6, 1>& rpy_xyz) {
  RigidTransform lc;
  lc.rotation = rotation_of_rpy(rpy_xyz(0), rpy_xyz(1), rpy_xyz(2));
  lc.translation = rpy_xyz.tail<3>();
  return lc.inverse();
}

RigidTransform parse_acfr_csv(const std::string& text, const std::string& source) {
  return transform_of_acfr(acfr_estimate(parse_acfr_rows(text, source)).value);
}

std::optional<AcfrEstimate> read_acfr_estimate(const std::filesystem::path& path) {
  const std::string s = hal::read_config_file(path);
  if (!is_acfr_csv(s)) return std::nullopt;
  return acfr_estimate(parse_acfr_rows(s, path.string()));
}

std::string describe(const AcfrEstimate& e) {
  return fmt::format(
      "ACFR's estimate from {} of its {} rows (as ACFR's assess step: rows 2 standard deviations "
      "or more out in any parameter dropped, then each parameter's values within 2 averaged)",
      e.kept_rows, e.rows);
}

RigidTransform read_transform(const std::filesystem::path& path) {
  const std::string s = hal::read_config_file(path);
  const std::string src = path.string();
  if (is_acfr_csv(s)) return parse_acfr_csv(s, src);
  hal::YamlMap doc = yaml_document(s, src);
  doc.require("T_camera_lidar");
  const auto rows = *doc.list("T_camera_lidar");
  if (rows.size() != 4) rows.fail("expected 4 rows");
  Eigen::Matrix4d t;
  for (std::size_t r = 0; r < 4; ++r) {
    const auto row = yaml_numbers(hal::YamlList(src, rows.node()[r], rows.key_path(r)), 4);
    for (std::size_t c = 0; c < 4; ++c)
      t(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = row[c];
  }
  // The rest of a result file is derived from T_camera_lidar or reports the fit.
  for (const char* other :
       {"camera_frame", "lidar_frame", "T_lidar_camera", "translation_camera_lidar_m",
        "quaternion_camera_lidar_xyzw", "rpy_camera_lidar_rad", "translation_lidar_camera_m",
        "quaternion_lidar_camera_xyzw", "rpy_lidar_camera_rad", "sigma", "trustworthy", "trust",
        "warnings", "range_walk", "poses_used", "mean_corner_reprojection_px", "poses",
        "acfr_csv"}) {
    doc.child(other);
  }
  doc.finish();
  RigidTransform out;
  out.rotation = t.topLeftCorner<3, 3>();
  out.translation = t.topRightCorner<3, 1>();
  if ((out.rotation * out.rotation.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-5 ||
      out.rotation.determinant() < 0) {
    doc.fail("T_camera_lidar", "the rotation part is not a rotation");
  }
  return out;
}

SensorFrames read_frames(const std::filesystem::path& path) {
  const std::string s = hal::read_config_file(path);
  if (is_acfr_csv(s)) return {};
  const YAML::Node root = hal::parse_yaml(s, path.string());
  SensorFrames frames;
  if (root.IsMap()) {
    hal::YamlMap doc(path.string(), root, "");
    doc.text("camera_frame", frames.camera);
    doc.text("lidar_frame", frames.lidar);
  }
  return frames;
}

std::string capture_frames_yaml(const SensorFrames& frames) {
  return fmt::format(
      "# The frame_id of the streams these pairs came from (zeus-calib capture).\n"
      "camera_frame: {}\nlidar_frame: {}\n",
      frames.camera, frames.lidar);
}

SensorFrames read_capture_frames(const std::filesystem::path& dir) {
  const auto file = dir / "frames.yaml";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return {};
  hal::YamlMap doc = yaml_document(hal::read_config_file(file), file.string());
  SensorFrames frames;
  doc.text("camera_frame", frames.camera);
  doc.text("lidar_frame", frames.lidar);
  doc.finish();
  return frames;
}

std::string zeusd_entry(const std::filesystem::path& result_file, const SensorFrames& frames,
                        bool camera_parent) {
  if (!frames.known()) {
    throw InputError(
        "the frames are not known: give --camera-frame and --lidar-frame (the frame_id of "
        "zeusd's camera and LIDAR drivers, by default their names)");
  }
  const std::string parent = camera_parent ? frames.camera : frames.lidar;
  const std::string child = camera_parent ? frames.lidar : frames.camera;
  return fmt::format(
      "# zeusd.yaml: under `transforms:` ({} in {}: zeusd takes {} from the file by its\n"
      "# camera_frame and lidar_frame, so the direction cannot be swapped by mistake)\n"
      "  - {{parent: {}, child: {}, from: \"{}\"}}\n",
      child, parent, camera_parent ? "T_camera_lidar" : "T_lidar_camera", parent, child,
      std::filesystem::absolute(result_file).lexically_normal().string());
}

}  // namespace zeus::calibration
