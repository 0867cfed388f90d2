// Bad input to the checker (a DBC, profile or recording it cannot read): the message names the
// file and line. The CLI exits 2 on it; a violation of the envelope is never an InputError.
#pragma once

#include <stdexcept>
#include <string>

namespace zeus::envelope {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace zeus::envelope
