#include "zeus/can/open_bus.hpp"

#include <fmt/format.h>

#include "zeus/hal/uri.hpp"

namespace zeus::can {
namespace {

constexpr hal::UriScheme kSchemes[] = {
    {"socketcan", "socketcan:<interface>", false},
    {"vbus", "vbus:<name>", false},
};

bool valid_name_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-' || c == '.';
}

// The target becomes an interface name (at most IFNAMSIZ-1 = 15 bytes) or a directory name.
void check_target(const hal::Uri& uri) {
  const bool socketcan = uri.scheme == "socketcan";
  if (uri.rest.empty()) {
    uri.fail(
        fmt::format("empty {} after '{}:'", socketcan ? "interface name" : "bus name", uri.scheme));
  }
  const std::size_t max_len = socketcan ? 15 : 64;
  if (uri.rest.size() > max_len) {
    uri.fail(fmt::format("name '{}' is longer than {} characters", uri.rest, max_len));
  }
  for (std::size_t i = 0; i < uri.rest.size(); ++i) {
    const char c = uri.rest[i];
    if (!valid_name_char(c) || (i == 0 && c == '.')) {
      uri.fail(fmt::format(
          "character '{}' at column {} not allowed in a name (use A-Z a-z 0-9 _ - ., not "
          "starting with '.')",
          c, uri.scheme.size() + 2 + i));
    }
  }
}

}  // namespace

BusUri parse_bus_uri(std::string_view text) {
  try {
    const hal::Uri uri = hal::parse_uri(text, {"bus", kSchemes});
    check_target(uri);
    return BusUri{uri.scheme, uri.rest};
  } catch (const hal::UriError& e) {
    throw BusError(e.what());
  }
}

std::unique_ptr<CanBus> open_bus(std::string_view uri, const BusOptions& options) {
  const BusUri parsed = parse_bus_uri(uri);
  if (parsed.scheme == "socketcan") return open_socketcan(parsed.target, options);
  return open_vbus(parsed.target, options);
}

}  // namespace zeus::can
