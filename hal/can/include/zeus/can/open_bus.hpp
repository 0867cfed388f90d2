// open_bus("socketcan:vcan0" | "vbus:bench"): the one way programs get a CanBus.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

#include "zeus/can/can_bus.hpp"
#include "zeus/hal/config_error.hpp"

namespace zeus::can {

// Opening failed: bad URI, missing interface, no kernel CAN, unusable vbus directory. The
// message names the URI and what to do.
class BusError : public hal::ConfigError {
 public:
  using hal::ConfigError::ConfigError;
};

struct BusUri {
  std::string scheme;  // "socketcan" or "vbus"
  std::string target;  // interface name or bus name
};

// Splits and checks a URI (the common grammar of zeus/hal/uri.hpp, no options); throws BusError
// naming the URI, the bad part and the accepted forms.
BusUri parse_bus_uri(std::string_view uri);

std::unique_ptr<CanBus> open_bus(std::string_view uri, const BusOptions& options = {});

// Backends directly (open_bus dispatches to these).
std::unique_ptr<CanBus> open_socketcan(std::string_view interface, const BusOptions& options = {});
std::unique_ptr<CanBus> open_vbus(std::string_view bus_name, const BusOptions& options = {});

// Directory holding the sockets of vbus `bus_name`: $ZEUS_VBUS_DIR/<name> if set, else
// $XDG_RUNTIME_DIR/zeus-vbus/<name>, else /tmp/zeus-vbus-<uid>/<name>.
std::string vbus_directory(std::string_view bus_name);

}  // namespace zeus::can
