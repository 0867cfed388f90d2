#include "zeus/interface/transforms.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

#include "zeus/interface/time.hpp"

namespace zeus::interface {
namespace {

Eigen::Quaterniond quaternion_of(const Transform& t) {
  const auto& q = t.rotation_xyzw;
  return Eigen::Quaterniond(q[3], q[0], q[1], q[2]);
}

Eigen::Vector3d vector_of(const std::array<double, 3>& v) {
  return {v[0], v[1], v[2]};
}

Transform make(const Eigen::Quaterniond& q_in, const Eigen::Vector3d& t) {
  const Eigen::Quaterniond q = q_in.normalized();
  return {{t.x(), t.y(), t.z()}, {q.x(), q.y(), q.z(), q.w()}};
}

}  // namespace

Transform Transform::from_matrix(const std::array<std::array<double, 4>, 4>& rows) {
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      r(i, j) = rows[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
  if (!r.allFinite() || (r * r.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
      r.determinant() < 0) {
    throw std::invalid_argument("the rotation part is not a rotation (orthonormal within 1e-6)");
  }
  if (rows[3][0] != 0 || rows[3][1] != 0 || rows[3][2] != 0 || rows[3][3] != 1) {
    throw std::invalid_argument("the last row of a rigid transform is [0, 0, 0, 1]");
  }
  return make(Eigen::Quaterniond(r), {rows[0][3], rows[1][3], rows[2][3]});
}

std::array<std::array<double, 4>, 4> Transform::matrix() const {
  const Eigen::Matrix3d r = quaternion_of(*this).normalized().toRotationMatrix();
  std::array<std::array<double, 4>, 4> out{};
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j)
      out[i][j] = r(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
    out[i][3] = translation_m[i];
  }
  out[3] = {0.0, 0.0, 0.0, 1.0};
  return out;
}

Transform Transform::inverse() const {
  const Eigen::Quaterniond q = quaternion_of(*this).normalized().conjugate();
  return make(q, -(q * vector_of(translation_m)));
}

Transform Transform::operator*(const Transform& child) const {
  const Eigen::Quaterniond q = quaternion_of(*this).normalized();
  return make(q * quaternion_of(child).normalized(),
              q * vector_of(child.translation_m) + vector_of(translation_m));
}

std::array<double, 3> Transform::apply(const std::array<double, 3>& point) const {
  const Eigen::Vector3d p =
      quaternion_of(*this).normalized() * vector_of(point) + vector_of(translation_m);
  return {p.x(), p.y(), p.z()};
}

bool is_valid_frame_name(std::string_view name) {
  if (name.empty() || name.size() > 256 || name.front() == '/') return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '.' || c == '/' || c == '-';
  });
}

std::optional<std::string> forest_problem(const std::vector<StaticTransform>& transforms,
                                          std::size_t& index) {
  std::map<std::string, std::string, std::less<>> parent_of;
  for (std::size_t i = 0; i < transforms.size(); ++i) {
    const StaticTransform& t = transforms[i];
    index = i;
    if (t.parent == t.child) return "frame '" + t.child + "' is its own parent";
    if (const auto it = parent_of.find(t.child); it != parent_of.end()) {
      return "frame '" + t.child + "' has a parent already ('" + it->second +
             "'); a frame has one parent";
    }
    parent_of.emplace(t.child, t.parent);
    // The only cycle this entry can close goes through it: up from its parent back to its child.
    std::string chain = t.child + " -> " + t.parent;
    std::set<std::string, std::less<>> seen{t.child};
    for (std::string frame = t.parent;;) {
      if (frame == t.child) return "a cycle (child -> parent): " + chain;
      if (!seen.insert(frame).second) break;
      const auto up = parent_of.find(frame);
      if (up == parent_of.end()) break;
      frame = up->second;
      chain += " -> " + frame;
    }
  }
  return std::nullopt;
}

TransformTree::TransformTree(std::vector<StaticTransform> edges) : transforms_(std::move(edges)) {
  std::size_t index = 0;
  if (const auto problem = forest_problem(transforms_, index)) {
    throw std::invalid_argument("transform " + std::to_string(index) + ": " + *problem);
  }
}

bool TransformTree::knows(std::string_view frame) const {
  return std::any_of(transforms_.begin(), transforms_.end(), [&](const StaticTransform& t) {
    return t.parent == frame || t.child == frame;
  });
}

std::vector<TransformTree::Step> TransformTree::path_to_root(std::string_view start) const {
  std::vector<Step> path{{std::string(start), Transform{}}};
  // A forest: at most one edge per child and no cycle, so this ends within size() steps.
  for (std::size_t steps = 0; steps <= transforms_.size(); ++steps) {
    const auto edge =
        std::find_if(transforms_.begin(), transforms_.end(),
                     [&](const StaticTransform& t) { return t.child == path.back().frame; });
    if (edge == transforms_.end()) break;
    path.push_back({edge->parent, edge->transform * path.back().frame_from_start});
  }
  return path;
}

std::optional<Transform> TransformTree::lookup(std::string_view target,
                                               std::string_view source) const {
  if (!knows(target) || !knows(source)) return std::nullopt;
  const auto from_source = path_to_root(source);
  const auto from_target = path_to_root(target);
  for (const Step& up : from_source) {
    for (const Step& other : from_target) {
      // The lowest common ancestor c: T_target_source = T_c_target^-1 * T_c_source.
      if (up.frame == other.frame) return other.frame_from_start.inverse() * up.frame_from_start;
    }
  }
  return std::nullopt;
}

TFMessage to_wire(const std::vector<StaticTransform>& transforms, std::int64_t stamp_ns,
                  std::vector<TransformStamped>& storage) {
  storage.assign(transforms.size(), TransformStamped{});
  for (std::size_t i = 0; i < transforms.size(); ++i) {
    const StaticTransform& t = transforms[i];
    TransformStamped& w = storage[i];
    w.header.stamp = to_time(stamp_ns);
    // Cyclone only reads the strings while writing; it never frees what it did not allocate.
    w.header.frame_id = const_cast<char*>(t.parent.c_str());
    w.child_frame_id = const_cast<char*>(t.child.c_str());
    w.transform.translation = {t.transform.translation_m[0], t.transform.translation_m[1],
                               t.transform.translation_m[2]};
    const auto& q = t.transform.rotation_xyzw;
    w.transform.rotation = {q[0], q[1], q[2], q[3]};
  }
  TFMessage message{};
  borrow(message.transforms, storage.data(), storage.size());
  return message;
}

std::vector<StaticTransform> from_wire(const TFMessage& message) {
  std::vector<StaticTransform> out;
  out.reserve(message.transforms._length);
  for (std::uint32_t i = 0; i < message.transforms._length; ++i) {
    const TransformStamped& w = message.transforms._buffer[i];
    StaticTransform t;
    t.parent = w.header.frame_id != nullptr ? w.header.frame_id : "";
    t.child = w.child_frame_id != nullptr ? w.child_frame_id : "";
    t.transform.translation_m = {w.transform.translation.x, w.transform.translation.y,
                                 w.transform.translation.z};
    t.transform.rotation_xyzw = {w.transform.rotation.x, w.transform.rotation.y,
                                 w.transform.rotation.z, w.transform.rotation.w};
    out.push_back(std::move(t));
  }
  return out;
}

}  // namespace zeus::interface
