#include "zeus/sim_world/rig.hpp"

#include <cmath>

#include "zeus/hal/yaml_reader.hpp"

namespace zeus::sim_world {
namespace {

using hal::YamlList;
using hal::YamlMap;

// A 4x4 matrix as four rows of four numbers (zeus-calib's `T_camera_lidar:`).
Pose read_matrix(YamlMap& map, std::string_view key) {
  auto rows = map.list(key);
  if (rows->size() != 4) rows->fail("expected 4 rows of 4 numbers");
  double m[4][4];
  for (std::size_t r = 0; r < 4; ++r) {
    const YamlList row(map.file(), rows->node()[r], rows->key_path(r));
    if (row.size() != 4) row.fail("expected 4 numbers");
    for (std::size_t c = 0; c < 4; ++c) m[r][c] = row.number(c);
  }
  if (m[3][0] != 0 || m[3][1] != 0 || m[3][2] != 0 || m[3][3] != 1)
    rows->fail(3, "the last row of a rigid transform is [0, 0, 0, 1]");
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double d = 0;
      for (int k = 0; k < 3; ++k) d += m[k][i] * m[k][j];
      if (std::fabs(d - (i == j ? 1.0 : 0.0)) > 1e-6)
        rows->fail("the rotation is not orthonormal (within 1e-6)");
    }
  return pose_of_rows(m);
}

// `key:` either a 4x4 matrix or {position: [x, y, z], rpy_rad: [r, p, y]}.
Pose read_transform(YamlMap& map, std::string_view key) {
  if (map.node()[std::string(key)].IsSequence()) return read_matrix(map, key);
  auto m = map.map(key);
  Vec3 t;
  double rpy[3] = {0, 0, 0};
  if (auto p = m->list("position")) {
    if (p->size() != 3) p->fail("expected [x, y, z] in metres");
    t = {p->number(0), p->number(1), p->number(2)};
  }
  if (auto r = m->list("rpy_rad")) {
    if (r->size() != 3) r->fail("expected [roll, pitch, yaw] in radians");
    for (std::size_t i = 0; i < 3; ++i) rpy[i] = r->number(i, -7, 7);
  }
  m->finish();
  return Pose::from_xyz_rpy(t, rpy[0], rpy[1], rpy[2]);
}

void read_lidar(YamlMap m, LidarRig& lidar) {
  std::string model = "vlp16";
  m.text("model", model);
  const auto parsed = lidar::parse_model(model);
  if (!parsed) m.fail("model", "not a LIDAR model (vlp16, vlp32c, hdl32e, hdl64e_s2, hdl64e_s3)");
  lidar.model = *parsed;
  std::filesystem::path calibration;
  if (m.path("calibration", calibration)) {
    lidar.calibration = lidar::load_calibration(calibration);
  } else {
    try {
      lidar.calibration = lidar::builtin_calibration(lidar.model);
    } catch (const std::exception& e) {
      m.fail("calibration", std::string("missing, and ") + e.what());
    }
  }
  m.number("rpm", lidar.rpm, 300, 1200);
  if (m.has("T_vehicle_lidar")) lidar.vehicle_from_lidar = read_transform(m, "T_vehicle_lidar");
  m.finish();
}

void read_camera(YamlMap m, CameraSetup& camera, const Pose& vehicle_from_lidar) {
  CameraIntrinsics& in = camera.rig.intrinsics;
  m.integer("width", in.width, 16, 8192);
  m.integer("height", in.height, 16, 8192);
  m.number("fx", in.fx, 1, 1e5);
  m.number("fy", in.fy, 1, 1e5);
  m.number("cx", in.cx, 0, 8192);
  m.number("cy", in.cy, 0, 8192);
  std::string model = "plumb_bob";
  m.text("model", model, {"plumb_bob", "rational_polynomial", "equidistant", "fisheye"});
  in.model = model == "plumb_bob"             ? DistortionModel::kPlumbBob
             : model == "rational_polynomial" ? DistortionModel::kRational
                                              : DistortionModel::kFisheye;
  if (auto d = m.list("distortion")) {
    const std::size_t max = in.model == DistortionModel::kRational  ? 8
                            : in.model == DistortionModel::kFisheye ? 4
                                                                    : 5;
    if (d->size() > max) d->fail("at most " + std::to_string(max) + " coefficients for " + model);
    in.distortion.clear();
    for (std::size_t i = 0; i < d->size(); ++i) in.distortion.push_back(d->number(i));
  }
  m.number("rate_hz", camera.rate_hz, 0.5, 120);
  m.integer("jpeg_quality", camera.jpeg_quality, 10, 100);
  m.number("exposure_gain", camera.rig.exposure_gain, 0.05, 20);
  // The camera's pose: T_vehicle_lidar * T_lidar_camera, with T_camera_lidar as zeus-calib
  // writes it (here or in its extrinsics file), or T_vehicle_camera given directly.
  const bool direct = m.has("T_vehicle_camera");
  const bool relative = m.has("T_camera_lidar");
  const bool from_file = m.has("extrinsics");
  if (int(direct) + int(relative) + int(from_file) > 1)
    m.fail("T_camera_lidar", "give one of T_vehicle_camera, T_camera_lidar, extrinsics");
  if (direct) camera.rig.vehicle_from_camera = read_transform(m, "T_vehicle_camera");
  if (relative)
    camera.rig.vehicle_from_camera =
        vehicle_from_lidar * read_transform(m, "T_camera_lidar").inverse();
  if (from_file) {
    std::filesystem::path file;
    m.path("extrinsics", file);
    const std::string name = file.string();
    // zeus-calib's result file: only its transform is read, its other keys are its own.
    YamlMap result(name, hal::parse_yaml(hal::read_config_file(file), name), "");
    result.require("T_camera_lidar", "a zeus-calib extrinsics file");
    camera.rig.vehicle_from_camera =
        vehicle_from_lidar * read_matrix(result, "T_camera_lidar").inverse();
  }
  m.finish();
}

}  // namespace

Pose pose_of_rows(const double (&m)[4][4]) {
  Pose p;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) p.r[r][c] = m[r][c];
  p.t = {m[0][3], m[1][3], m[2][3]};
  return p;
}

SensorRig default_rig() {
  SensorRig rig;
  rig.lidar.model = lidar::Model::kVlp16;
  rig.lidar.calibration = lidar::builtin_calibration(lidar::Model::kVlp16);
  rig.lidar.vehicle_from_lidar = Pose::from_xyz_rpy({1.2, 0, 1.9}, 0, 0, 0);
  rig.camera.rig.vehicle_from_camera = forward_camera_mount({1.5, 0, 1.5});
  return rig;
}

SensorRig parse_rig(const std::string& yaml, const std::filesystem::path& file) {
  const std::string name = file.string();
  YamlMap root(name, hal::parse_yaml(yaml, name), "");
  SensorRig rig = default_rig();
  if (auto m = root.map("lidar")) read_lidar(*m, rig.lidar);
  if (auto m = root.map("camera")) read_camera(*m, rig.camera, rig.lidar.vehicle_from_lidar);
  if (auto m = root.map("gnss")) {
    if (auto a = m->list("antenna")) {
      if (a->size() != 3) a->fail("expected [x, y, z] in metres (vehicle frame)");
      rig.gnss_antenna = {a->number(0), a->number(1), a->number(2)};
    }
    m->finish();
  }
  root.finish();
  return rig;
}

SensorRig load_rig(const std::filesystem::path& path) {
  return parse_rig(hal::read_config_file(path), path);
}

}  // namespace zeus::sim_world
