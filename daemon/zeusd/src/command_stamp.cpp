#include "zeus/daemon/command_stamp.hpp"

#include <algorithm>

namespace zeus::daemon {

std::int64_t command_stamp_mono(const CommandStampInputs& in) {
  const std::int64_t made_mono_ns = in.sender_stamp_wall_ns - (in.now.real_ns - in.now.mono_ns);
  std::int64_t stamp = std::min(in.received_mono_ns, made_mono_ns);
  stamp = std::max(stamp, in.previous_stamp_ns);
  return std::min(stamp, in.step_ns);
}

}  // namespace zeus::daemon
