// Allocation counting for "allocates nothing" tests: linking zeus_test_counting_new replaces the
// global operator new of that test binary with one that counts every call.
#pragma once

#include <cstddef>

namespace zeus::testing {

// Calls of the global operator new (and new[]) so far in this process.
std::size_t allocations();

}  // namespace zeus::testing
