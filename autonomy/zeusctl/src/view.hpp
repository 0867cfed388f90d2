// What `zeusctl status` and `zeusctl watch` print, as pure functions of the received samples.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "zeus/client/client.hpp"

namespace zeus::zeusctl {

// now_ns: wall clock, for the age of the samples themselves. supervisor: the zeusd this
// session listens to ("GUID (how chosen)"), shown when given. Text from the wire (names,
// rejections, faults) is shown escaped: it must not drive the terminal.
std::string render_status(const std::optional<client::Status>& status,
                          const std::optional<client::VehicleState>& state, std::int64_t now_ns,
                          const std::string& self_id, const std::string& supervisor = {});

}  // namespace zeus::zeusctl
