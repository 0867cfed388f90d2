// candump (can-utils) text formats <-> CanFrame.
//   kLog       `(1579857014.345944) can0 1F0#804A0F0000000000`  (candump -L / -l files)
//              CAN FD `123##1<hex>` (flag nibble: 1 BRS, 2 ESI), remote `123#R` / `123#R5`,
//              error frames: 8-digit id with bit 0x20000000 (CAN_ERR_FLAG)
//   kPlain     `  vcan0  1F0   [8]  80 4A 0F 00 00 00 00 00`  (FD: `[12]`, remote:
//              `remote request`, extended ids printed with 8 digits)
//   kAbsolute  `(1579857014.345944)  vcan0  1F0   [8]  ...`   (candump -ta)
//   kZero      `(000.000000)  vcan0  ...`  time since the first frame  (-tz)
//   kDelta     `(000.001234)  vcan0  ...`  time since the previous frame (-td)
//   kDate      `(2020-01-24 10:10:14.345944)  vcan0  ...`  (-tA; read and written as UTC)
// Readers accept every format on every line (auto-detected), blank lines and `#` comments.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>

#include "zeus/dbc/can_frame.hpp"
#include "zeus/dbc/result.hpp"

namespace zeus::dbc {

enum class CandumpFormat : std::uint8_t { kLog, kPlain, kAbsolute, kZero, kDelta, kDate };

struct CandumpRecord {
  CanFrame frame;  // frame.stamp_ns: as written (absolute, or relative for -tz/-td)
  std::string interface;
  bool has_stamp = false;
};

// One line. Errors: "col N: expected X, found Y". Empty/comment lines give an error too; use
// is_candump_skippable first or the reader.
Result<CandumpRecord> parse_candump_line(std::string_view line);
bool is_candump_skippable(std::string_view line);

// Line by line from a stream. A bad line yields an error naming "source:line:col" and the
// reader moves on to the next line, so one bad line never loses the rest of the log.
class CandumpReader {
 public:
  explicit CandumpReader(std::istream& in, std::string source_name = "-");
  // nullopt at end of input.
  std::optional<Result<CandumpRecord>> next();
  std::size_t line_number() const { return line_number_; }
  // The text of the line the last next() read (without its line end and a leading BOM).
  const std::string& line() const { return line_; }

 private:
  std::istream& in_;
  std::string source_name_;
  std::string line_;
  std::size_t line_number_ = 0;
};

// Formats one record (no trailing newline). -tz/-td need the writer's state; the free
// function takes the reference stamp explicitly.
std::string format_candump(const CandumpRecord& record, CandumpFormat format,
                           std::int64_t reference_stamp_ns = 0);

class CandumpWriter {
 public:
  CandumpWriter(std::ostream& out, CandumpFormat format);
  void write(const CandumpRecord& record);
  void write(const CanFrame& frame, std::string_view interface);

 private:
  std::ostream& out_;
  CandumpFormat format_;
  std::optional<std::int64_t> first_stamp_ns_;
  std::optional<std::int64_t> previous_stamp_ns_;
};

}  // namespace zeus::dbc
