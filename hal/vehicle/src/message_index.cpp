#include "zeus/vehicle/message_index.hpp"

namespace zeus::vehicle {

MessageIndex::MessageIndex(const std::vector<MessageSpec>& specs) {
  standard_.fill(-1);
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const auto& m = *specs[i].message;
    if (m.extended) {
      extended_.emplace_back(m.id, i);
    } else {
      standard_[m.id & 0x7FF] = static_cast<std::int8_t>(i);
    }
  }
}

std::optional<std::size_t> MessageIndex::find(const dbc::CanFrame& frame) const {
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

}  // namespace zeus::vehicle
