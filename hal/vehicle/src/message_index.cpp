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

}  // namespace zeus::vehicle
