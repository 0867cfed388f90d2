// Which profile message a frame is, in O(1) for standard ids.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "zeus/dbc/can_frame.hpp"
#include "zeus/vehicle/profile.hpp"

namespace zeus::vehicle {

class MessageIndex {
 public:
  explicit MessageIndex(const std::vector<MessageSpec>& specs);
  // The index into `specs` of the frame's message; nullopt for other ids, remote and error frames.
  // Inline: it runs for every frame on the bus.
  std::optional<std::size_t> find(const dbc::CanFrame& frame) const {
    if (frame.error || frame.remote) return std::nullopt;
    if (!frame.extended) {
      if (frame.id > 0x7FF) return std::nullopt;
      const auto i = standard_[frame.id];
      if (i < 0) return std::nullopt;
      return static_cast<std::size_t>(i);
    }
    for (const auto& [id, i] : extended_) {
      if (id == frame.id) return i;
    }
    return std::nullopt;
  }

 private:
  std::array<std::int8_t, 2048> standard_{};  // -1 none, else index
  std::vector<std::pair<std::uint32_t, std::size_t>> extended_;
};

}  // namespace zeus::vehicle
