#include "zeus/daemon/transforms_config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <stdexcept>

namespace zeus::daemon {
namespace {

using hal::YamlList;
using hal::YamlMap;
using interface::StaticTransform;
using interface::Transform;

// No vehicle is a kilometre long: a bigger offset is a typo (millimetres for metres).
constexpr double kMaxOffsetM = 1000.0;

template <std::size_t N>
bool read_numbers(YamlMap& map, std::string_view key, std::array<double, N>& out, double bound) {
  const YAML::Node node = map.child(key);
  if (!map.given(node, key)) return false;
  if (!node.IsSequence() || node.size() != N)
    map.fail(key, fmt::format("expected a list of {} numbers", N));
  const YamlList list(map.file(), node, map.key_path(key));
  for (std::size_t i = 0; i < N; ++i) out[i] = list.number(i, -bound, bound);
  return true;
}

void check_frame(YamlMap& item, std::string_view key, const std::string& name) {
  if (name.empty()) item.fail(key, "missing (a frame name, e.g. base_link or a driver's frame_id)");
  if (!interface::is_valid_frame_name(name))
    item.fail(key, "not a frame name (letters, digits, _ . / -, no leading /)");
}

// A 4x4 matrix of zeus-calib's file as a rigid transform.
Transform read_matrix(YamlMap& doc, std::string_view key) {
  doc.require(key, "a zeus-calib extrinsics file has it");
  const YamlList rows = *doc.list(key);
  if (rows.size() != 4) rows.fail("expected 4 rows of 4 numbers");
  std::array<std::array<double, 4>, 4> m{};
  for (std::size_t r = 0; r < 4; ++r) {
    const YamlList row(doc.file(), rows.node()[r], rows.key_path(r));
    if (row.size() != 4) row.fail("expected 4 numbers");
    for (std::size_t c = 0; c < 4; ++c) m[r][c] = row.number(c);
  }
  try {
    return Transform::from_matrix(m);
  } catch (const std::invalid_argument& e) {
    doc.fail(key, e.what());
  }
}

double distance(const Transform& a, const Transform& b) {
  const auto ma = a.matrix(), mb = b.matrix();
  double d = 0.0;
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 4; ++j) d = std::max(d, std::abs(ma[i][j] - mb[i][j]));
  return d;
}

}  // namespace

Transform transform_from_extrinsics(const std::filesystem::path& file, const std::string& parent,
                                    const std::string& child, const YamlMap& entry) {
  const std::string name = file.string();
  YamlMap doc(name, hal::parse_yaml(hal::read_config_file(file), name), "");
  std::string camera, lidar;
  doc.text("camera_frame", camera);
  doc.text("lidar_frame", lidar);
  for (const char* key : {"camera_frame", "lidar_frame"}) {
    if ((key[0] == 'c' ? camera : lidar).empty()) {
      doc.fail(key,
               "missing: the file does not name its frames, so which way its transform goes "
               "cannot be checked; write it again with zeus-calib extrinsics (or convert) "
               "--camera-frame NAME --lidar-frame NAME, the frame_id of the drivers");
    }
  }
  const Transform camera_lidar = read_matrix(doc, "T_camera_lidar");
  // Only zeus-calib's transform is read; its other keys report the fit. The inverse it also
  // holds must agree, so a matrix edited by hand in one place is caught.
  if (doc.has("T_lidar_camera")) {
    const Transform lidar_camera = read_matrix(doc, "T_lidar_camera");
    if (distance(lidar_camera, camera_lidar.inverse()) > 1e-6)
      doc.fail("T_lidar_camera", "is not the inverse of T_camera_lidar (edited by hand?)");
  }
  if (parent == camera && child == lidar) return camera_lidar;  // the LIDAR's pose in the camera
  if (parent == lidar && child == camera) return camera_lidar.inverse();
  entry.fail("from", fmt::format("{} calibrates camera frame '{}' and LIDAR frame '{}', but this "
                                 "entry is parent '{}', child '{}': name those two frames, in "
                                 "either order",
                                 name, camera, lidar, parent, child));
}

std::vector<StaticTransform> read_transforms(YamlMap& root) {
  const std::optional<YamlList> list = root.list("transforms");
  if (!list) return {};
  std::vector<StaticTransform> out;
  std::vector<std::pair<hal::ConfigPlace, std::string>> child_place;  // per entry, for the tree
  for (std::size_t i = 0; i < list->size(); ++i) {
    YamlMap item = list->map(i);
    StaticTransform t;
    item.text("parent", t.parent);
    item.text("child", t.child);
    std::filesystem::path from;
    const bool has_from = item.path("from", from);
    std::array<double, 3> translation{};
    std::array<double, 4> rotation{};
    const bool has_translation = read_numbers(item, "translation_m", translation, kMaxOffsetM);
    const bool has_rotation = read_numbers(item, "rotation_xyzw", rotation, 2.0);
    item.finish();
    check_frame(item, "parent", t.parent);
    check_frame(item, "child", t.child);
    if (has_from && (has_translation || has_rotation)) {
      item.fail(has_translation ? "translation_m" : "rotation_xyzw",
                "given together with 'from': take the transform from the file or give it here");
    }
    if (has_from) {
      if (!std::filesystem::is_regular_file(from)) item.fail("from", "not a readable file");
      t.transform = transform_from_extrinsics(from, t.parent, t.child, item);
    } else {
      if (!has_translation) item.fail("translation_m", "missing ([x, y, z] in metres, or 'from')");
      if (!has_rotation) item.fail("rotation_xyzw", "missing ([x, y, z, w], or 'from')");
      const double norm = std::sqrt(rotation[0] * rotation[0] + rotation[1] * rotation[1] +
                                    rotation[2] * rotation[2] + rotation[3] * rotation[3]);
      if (std::abs(norm - 1.0) > interface::kUnitQuaternionTolerance) {
        item.fail("rotation_xyzw", fmt::format("not a unit quaternion (norm {:.6f}, more than {:g} "
                                               "from 1; the order is x, y, z, w)",
                                               norm, interface::kUnitQuaternionTolerance));
      }
      for (double& q : rotation) q /= norm;
      t.transform = Transform{translation, rotation};
    }
    child_place.emplace_back(hal::place_of(item.file(), item.node()["child"]),
                             item.key_path("child"));
    out.push_back(std::move(t));
  }
  std::size_t index = 0;
  if (const auto problem = interface::forest_problem(out, index)) {
    throw hal::ConfigError(child_place[index].first, child_place[index].second, *problem,
                           out[index].child);
  }
  return out;
}

FrameMismatches frame_mismatches(const std::vector<StaticTransform>& tree,
                                 const std::vector<std::string>& driver_frames) {
  FrameMismatches out;
  if (tree.empty()) return out;
  const auto in_tree = [&](const std::string& frame) {
    return std::any_of(tree.begin(), tree.end(), [&](const StaticTransform& t) {
      return t.parent == frame || t.child == frame;
    });
  };
  const auto is_parent = [&](const std::string& frame) {
    return std::any_of(tree.begin(), tree.end(),
                       [&](const StaticTransform& t) { return t.parent == frame; });
  };
  const auto stamped = [&](const std::string& frame) {
    return std::find(driver_frames.begin(), driver_frames.end(), frame) != driver_frames.end();
  };
  for (const auto& frame : driver_frames) {
    const bool listed =
        std::find(out.unplaced.begin(), out.unplaced.end(), frame) != out.unplaced.end();
    if (!in_tree(frame) && !listed) out.unplaced.push_back(frame);
  }
  for (const auto& t : tree) {
    if (!is_parent(t.child) && !stamped(t.child)) out.unpublished.push_back(t.child);
  }
  return out;
}

}  // namespace zeus::daemon
