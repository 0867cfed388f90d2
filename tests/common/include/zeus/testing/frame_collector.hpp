// A safety::FrameSink that keeps every frame it is given, for tests that look at what an
// encoder or the simulated ECU emitted. (Include it from targets that link zeus_safety.)
#pragma once

#include <vector>

#include "zeus/safety/actuation.hpp"

namespace zeus::testing {

struct FrameCollector final : safety::FrameSink {
  std::vector<dbc::CanFrame> frames;
  void send(const dbc::CanFrame& frame) override { frames.push_back(frame); }
};

}  // namespace zeus::testing
