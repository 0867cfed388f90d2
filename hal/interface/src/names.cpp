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

const char* to_string(RequestKind kind) {
  switch (kind) {
    case RequestKind::kArm:
      return "arm";
    case RequestKind::kDisarm:
      return "disarm";
    case RequestKind::kEngage:
      return "engage";
    case RequestKind::kDisengage:
      return "disengage";
    case RequestKind::kReset:
      return "reset";
    case RequestKind::kEstop:
      return "estop";
  }
  return "unknown";
}

std::optional<RequestKind> request_kind_from_code(std::uint8_t code) {
  if (code >= static_cast<std::uint8_t>(RequestKind::kArm) &&
      code <= static_cast<std::uint8_t>(RequestKind::kEstop)) {
    return static_cast<RequestKind>(code);
  }
  return std::nullopt;
}

}  // namespace zeus::interface
