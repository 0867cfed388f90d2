// spdlog set-up for zeusd: "text" for people, "json" (one object per line) for journald/jq.
// Messages are written as `event key=value ...` so both formats stay grep- and parse-friendly.
#pragma once

#include <string>

namespace zeus::daemon {

// Installs the default logger (stderr). Throws std::invalid_argument on an unknown level/format.
void setup_logging(const std::string& level, const std::string& format);

}  // namespace zeus::daemon
