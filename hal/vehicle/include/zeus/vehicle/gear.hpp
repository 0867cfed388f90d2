// The gear a car is in or is asked for: what a profile's `gear` quantities carry (their number
// is the enumerator's), and the gear the safety core reasons about. Header only, so the core
// can use it without linking the profile loader.
#pragma once

#include <cstdint>

namespace zeus::vehicle {

enum class Gear : std::uint8_t {
  kNone,  // no request / unknown
  kPark,
  kReverse,
  kNeutral,
  kDrive,
};
constexpr int kGearCount = 5;

}  // namespace zeus::vehicle
