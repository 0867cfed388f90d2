// Errors in calibration input: a file, key or value the user gave that cannot be used.
#pragma once

#include <stdexcept>
#include <string>

namespace zeus::calibration {

// what() names the place ("file:line:col: key: problem (value)") so the user can fix it.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace zeus::calibration
