// The gear a car is in or is asked for: what a profile's `gear` quantities carry (their number
// is the enumerator's), the gear the safety core reasons about, the simulated car's, and the
// wire's (zeus_msgs.idl Gear_Constants, checked in zeus/link/wire_codes.hpp). Header only, so
// the core can use it without linking the profile loader.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace zeus::vehicle {

enum class Gear : std::uint8_t {
  kNone,  // no request / unknown
  kPark,
  kReverse,
  kNeutral,
  kDrive,
};
constexpr int kGearCount = 5;

// The one name table. Each gear has two spellings: its letter (logs, zeusctl, the status view)
// and its word (profile `map:` entries, the simulator's state and control lines); kNone is
// "none" in both.
struct GearName {
  Gear gear;
  const char* letter;
  const char* word;
};
inline constexpr std::array<GearName, kGearCount> kGearNames{{
    {Gear::kNone, "none", "none"},
    {Gear::kPark, "P", "park"},
    {Gear::kReverse, "R", "reverse"},
    {Gear::kNeutral, "N", "neutral"},
    {Gear::kDrive, "D", "drive"},
}};

// The letter ("?" for a value that is no gear).
constexpr const char* to_string(Gear gear) {
  for (const auto& name : kGearNames) {
    if (name.gear == gear) return name.letter;
  }
  return "?";
}

// The word ("?" for a value that is no gear).
constexpr const char* gear_word(Gear gear) {
  for (const auto& name : kGearNames) {
    if (name.gear == gear) return name.word;
  }
  return "?";
}

// Either spelling, in any case ("D", "d", "drive", "Drive"); "none" is kNone.
constexpr std::optional<Gear> parse_gear(std::string_view text) {
  const auto same = [](std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const auto lower = [](char c) {
        return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c;
      };
      if (lower(a[i]) != lower(b[i])) return false;
    }
    return true;
  };
  for (const auto& name : kGearNames) {
    if (same(text, name.letter) || same(text, name.word)) return name.gear;
  }
  return std::nullopt;
}

}  // namespace zeus::vehicle
