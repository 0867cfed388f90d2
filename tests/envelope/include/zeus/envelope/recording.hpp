// candump -L recordings, read here (not with zeus_dbc):
//   (1797202445.163096) bench 061#E8030000000000A4 T
// stamp in seconds with 6 (or 9) decimals, the interface, the frame (3 hex digits: standard
// id, 8: extended; `##F<hex>` CAN FD; `#R` remote; an 8-digit id with 0x20000000 set: an
// error frame), then candump -x's optional direction: T (this node transmitted the frame),
// R (it received it). zeusd writes T on its own frames and R on the rest (docs/zeusd.md);
// a recording without marks (candump -L on the bus) leaves every frame's sender unknown.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace zeus::envelope {

enum class Direction : std::uint8_t { kUnknown, kTransmitted, kReceived };

struct RecordedFrame {
  int line = 0;
  std::int64_t stamp_ns = 0;
  std::string interface;
  std::uint32_t id = 0;
  bool extended = false;
  bool fd = false;
  bool remote = false;
  bool error = false;
  std::uint8_t fd_flags = 0;
  std::uint8_t length = 0;
  std::array<std::uint8_t, 64> data{};
  Direction direction = Direction::kUnknown;
};

struct Recording {
  std::string source;
  std::vector<RecordedFrame> frames;
};

// Blank lines and `#` comments are skipped; anything else that is not a frame line is an
// InputError naming source:line:column.
Recording parse_recording(std::string_view text, const std::string& source);
Recording read_recording(const std::filesystem::path& path);

// The frame as a candump -L line (with its direction mark), e.g. to write a changed copy.
std::string format_frame(const RecordedFrame& frame);
void write_recording(const std::filesystem::path& path, const Recording& recording);

}  // namespace zeus::envelope
