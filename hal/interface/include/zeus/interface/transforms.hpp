// Static transforms between named frames, as tf2 keeps them: each is the pose of a child frame
// in its parent (p_parent = rotation * p_child + translation), each child has one parent, and
// the frames form a forest (no cycles). zeusd publishes them on rt/tf_static (TFMessage); the
// client looks up any pair of frames of one tree through it, composing and inverting along the
// way. Plain arrays, so a user needs no particular geometry library.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "zeus/interface/messages.hpp"

namespace zeus::interface {

struct Transform {
  std::array<double, 3> translation_m{0.0, 0.0, 0.0};
  std::array<double, 4> rotation_xyzw{0.0, 0.0, 0.0, 1.0};  // unit quaternion

  // From a 4x4 rigid transform [R t; 0 0 0 1], row-major. The rotation part must be a rotation
  // (orthonormal within 1e-6, determinant +1): std::invalid_argument otherwise.
  static Transform from_matrix(const std::array<std::array<double, 4>, 4>& rows);
  std::array<std::array<double, 4>, 4> matrix() const;
  Transform inverse() const;
  // (*this) * child: T_a_c = T_a_b * T_b_c.
  Transform operator*(const Transform& child) const;
  std::array<double, 3> apply(const std::array<double, 3>& point) const;
};

// How far a quaternion's norm may be from 1 before it is refused rather than normalised (a
// hand-typed 0.7071 is within it; four made-up numbers are not).
inline constexpr double kUnitQuaternionTolerance = 1e-4;

struct StaticTransform {
  std::string parent;   // header.frame_id
  std::string child;    // child_frame_id
  Transform transform;  // the child's pose in the parent: T_parent_child
};

// A frame name tf2 accepts: not empty, no leading '/', letters, digits and _ . / - only, at most
// 256 characters.
bool is_valid_frame_name(std::string_view name);

// Why these transforms are not a forest of frames, naming the first entry (by index) at fault:
// a frame equal to its parent, a second parent for a child, a cycle ("a -> b -> a"). nullopt
// when they are one. `index` is set to the entry at fault.
std::optional<std::string> forest_problem(const std::vector<StaticTransform>& transforms,
                                          std::size_t& index);

class TransformTree {
 public:
  TransformTree() = default;
  // std::invalid_argument with forest_problem()'s sentence unless the transforms are a forest.
  explicit TransformTree(std::vector<StaticTransform> edges);

  // T_target_source, the pose of `source` in `target` (p_target = T * p_source), composed
  // along the tree through their common ancestor; nullopt when either frame is unknown or they
  // are in different trees. The same frame twice is the identity, if the frame is known.
  std::optional<Transform> lookup(std::string_view target, std::string_view source) const;
  const std::vector<StaticTransform>& transforms() const { return transforms_; }
  bool knows(std::string_view frame) const;

 private:
  // From `start` up to its tree's root: each frame on the way and T_frame_start.
  struct Step {
    std::string frame;
    Transform frame_from_start;
  };
  std::vector<Step> path_to_root(std::string_view start) const;

  std::vector<StaticTransform> transforms_;
};

// The wire form: one TFMessage holding every transform, each stamped `stamp_ns` (wall clock).
// The message points into `transforms` (frame names) and `storage`, which must outlive it.
TFMessage to_wire(const std::vector<StaticTransform>& transforms, std::int64_t stamp_ns,
                  std::vector<TransformStamped>& storage);
std::vector<StaticTransform> from_wire(const TFMessage& message);

}  // namespace zeus::interface
