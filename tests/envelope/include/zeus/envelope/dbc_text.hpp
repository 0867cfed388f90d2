// The few parts of a DBC file the checker needs, read from the text itself: BO_ (id, name,
// length), SG_ (start bit, length, byte order, sign, factor, offset, min, max) and the
// GenMsgCycleTime attribute. Everything else (comments, value tables, other attributes) is
// skipped; a malformed BO_/SG_ line is an InputError naming file:line.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "zeus/envelope/bits.hpp"

namespace zeus::envelope {

struct SignalDef {
  std::string name;
  BitField bits;
  double factor = 1.0;
  double offset = 0.0;
  double minimum = 0.0;
  double maximum = 0.0;
  int line = 0;

  // Physical value of a raw field.
  double physical(std::uint64_t raw) const {
    return static_cast<double>(to_signed(bits, raw)) * factor + offset;
  }
  // The DBC states a range ([0|0] means none).
  bool has_range() const { return minimum != 0.0 || maximum != 0.0; }
};

struct MessageDef {
  std::uint32_t id = 0;
  bool extended = false;
  std::string name;
  int length = 0;
  std::optional<double> cycle_ms;  // BA_ "GenMsgCycleTime"
  std::vector<SignalDef> signals;
  int line = 0;

  const SignalDef* signal(std::string_view signal_name) const;
};

struct DbcText {
  std::string source;
  std::vector<MessageDef> messages;

  const MessageDef* find(std::string_view name) const;
};

DbcText parse_dbc_text(std::string_view text, const std::string& source);
DbcText read_dbc_text(const std::filesystem::path& path);

}  // namespace zeus::envelope
