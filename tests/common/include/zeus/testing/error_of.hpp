// The message of the error a call throws, for tests that check what an error says: an error of
// another type escapes (and fails the test), no error at all gives `none`.
#pragma once

#include <string>
#include <utility>

namespace zeus::testing {

template <class Error, class Call>
std::string error_of(Call&& call, std::string none = "no error") {
  try {
    std::forward<Call>(call)();
  } catch (const Error& e) {
    return e.what();
  }
  return none;
}

}  // namespace zeus::testing
