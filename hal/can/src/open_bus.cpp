#include "zeus/can/open_bus.hpp"

#include <fmt/format.h>

namespace zeus::can {
namespace {

constexpr const char* kForms = "expected 'socketcan:<interface>' or 'vbus:<name>'";

bool valid_name_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-' || c == '.';
}

}  // namespace

BusUri parse_bus_uri(std::string_view uri) {
  const auto colon = uri.find(':');
  if (colon == std::string_view::npos) {
    throw BusError(fmt::format("bus URI '{}': no scheme; {}", uri, kForms));
  }
  BusUri out{std::string(uri.substr(0, colon)), std::string(uri.substr(colon + 1))};
  if (out.scheme != "socketcan" && out.scheme != "vbus") {
    throw BusError(fmt::format("bus URI '{}': unknown scheme '{}'; {}", uri, out.scheme, kForms));
  }
  if (out.target.empty()) {
    throw BusError(fmt::format("bus URI '{}': empty {} after '{}:'", uri,
                               out.scheme == "vbus" ? "bus name" : "interface name", out.scheme));
  }
  // Interface names are at most 15 bytes (IFNAMSIZ-1); bus names become a directory name.
  const std::size_t max_len = out.scheme == "socketcan" ? 15 : 64;
  if (out.target.size() > max_len) {
    throw BusError(fmt::format("bus URI '{}': name '{}' is longer than {} characters", uri,
                               out.target, max_len));
  }
  for (std::size_t i = 0; i < out.target.size(); ++i) {
    const char c = out.target[i];
    if (!valid_name_char(c) || (i == 0 && c == '.')) {
      throw BusError(fmt::format(
          "bus URI '{}': character '{}' at column {} not allowed in a name (use A-Z a-z 0-9 _ - ., "
          "not starting with '.')",
          uri, c, colon + 2 + i));
    }
  }
  return out;
}

std::unique_ptr<CanBus> open_bus(std::string_view uri, const BusOptions& options) {
  const BusUri parsed = parse_bus_uri(uri);
  if (parsed.scheme == "socketcan") return open_socketcan(parsed.target, options);
  return open_vbus(parsed.target, options);
}

}  // namespace zeus::can
