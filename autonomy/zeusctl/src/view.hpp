// What `zeusctl status` and `zeusctl watch` print, as pure functions of the received samples.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "zeus/client/client.hpp"

namespace zeus::zeusctl {

// now_ns: wall clock, for the age of the samples themselves. supervisor: the zeusd this
// session listens to ("GUID (how chosen)"), shown when given. Text from the wire (names,
// rejections, faults) is shown escaped: it must not drive the terminal.
std::string render_status(const std::optional<client::Status>& status,
                          const std::optional<client::VehicleState>& state, std::int64_t now_ns,
                          const std::string& self_id, const std::string& supervisor = {});

// `zeusctl tf`: each static transform as parent -> child, translation (m), quaternion (x, y, z,
// w) and roll/pitch/yaw (deg, R = Rz(yaw) Ry(pitch) Rx(roll)).
std::string render_transforms(const std::vector<interface::StaticTransform>& transforms);
// `zeusctl tf PARENT CHILD`: the pose of CHILD in PARENT and its 4x4 matrix (p_parent = T p_child).
std::string render_lookup(const std::string& parent, const std::string& child,
                          const interface::Transform& transform);

}  // namespace zeus::zeusctl
