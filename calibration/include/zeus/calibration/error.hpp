// Errors in calibration input: a file, key or value the user gave that cannot be used.
#pragma once

#include <string>
#include <utility>

#include "zeus/hal/config_error.hpp"

namespace zeus::calibration {

// what() names the place ("file:line:col: key: problem (value)") so the user can fix it. The
// calibration files are read with the strict YAML reader, whose errors are hal::ConfigError:
// this is one too, so a caller catches every input error as hal::ConfigError.
class InputError : public hal::ConfigError {
 public:
  explicit InputError(std::string what) : hal::ConfigError({}, {}, std::move(what)) {}
};

}  // namespace zeus::calibration
