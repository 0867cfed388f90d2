#include "zeus/interface/names.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>

namespace zeus::interface {

std::string to_string(const dds_guid_t& guid) {
  std::string out;
  out.reserve(2 * sizeof guid.v);
  for (const auto byte : guid.v) out += fmt::format("{:02x}", byte);
  return out;
}

const char* to_string(Gear gear) {
  switch (gear) {
    case Gear::kPark:
      return "P";
    case Gear::kReverse:
      return "R";
    case Gear::kNeutral:
      return "N";
    case Gear::kDrive:
      return "D";
    case Gear::kUnknown:
      break;
  }
  return "?";
}

std::optional<Gear> gear_from_string(std::string_view text) {
  std::string lower(text);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower == "p" || lower == "park") return Gear::kPark;
  if (lower == "r" || lower == "reverse") return Gear::kReverse;
  if (lower == "n" || lower == "neutral") return Gear::kNeutral;
  if (lower == "d" || lower == "drive") return Gear::kDrive;
  return std::nullopt;
}

}  // namespace zeus::interface
