// The frames the bus tests send, on vbus (tests/hal_can) and on a kernel vcan (tests/vm).
#pragma once

#include <cstdint>
#include <initializer_list>

#include "zeus/can/can_bus.hpp"

namespace zeus::can::test {

// A frame carrying exactly `bytes` (its length is their count).
inline CanFrame frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes,
                      bool extended = false) {
  CanFrame f;
  f.id = id;
  f.extended = extended;
  for (auto b : bytes) f.data[f.len++] = b;
  return f;
}

}  // namespace zeus::can::test
