#include "zeus/interface/names.hpp"

#include <fmt/format.h>

namespace zeus::interface {

std::string to_string(const dds_guid_t& guid) {
  std::string out;
  out.reserve(2 * sizeof guid.v);
  for (const auto byte : guid.v) out += fmt::format("{:02x}", byte);
  return out;
}

}  // namespace zeus::interface
