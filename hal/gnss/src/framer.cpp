#include "zeus/gnss/framer.hpp"

#include <algorithm>
#include <cstring>
#include <numeric>

namespace zeus::gnss {
namespace {

constexpr std::uint8_t kBinarySync0 = 0xAA;
constexpr std::uint8_t kBinarySync1 = 0x44;
constexpr std::uint8_t kLongHeader = 0x12;
constexpr std::uint8_t kShortHeader = 0x13;
constexpr std::size_t kShortHeaderBytes = 12;
constexpr std::size_t kCrcBytes = 4;

bool is_line_sync(std::uint8_t c) {
  return c == '$' || c == '!' || c == '#' || c == '%';
}
bool is_printable(std::uint8_t c) {
  return c >= 0x20 && c <= 0x7E;
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

std::uint32_t read_u32_le(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t crc = i;
    for (int bit = 0; bit < 8; ++bit) crc = (crc & 1U) ? (crc >> 1) ^ 0xEDB88320U : crc >> 1;
    table[i] = crc;
  }
  return table;
}

bool valid_nmea_address(std::string_view address) {
  // Standard addresses are 5 letters; proprietary ones (P + maker + type) run longer.
  if (address.size() < 2 || address.size() > 8) return false;
  return std::all_of(address.begin(), address.end(),
                     [](char c) { return (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'); });
}

}  // namespace

const char* to_string(FrameError error) {
  switch (error) {
    case FrameError::kNmeaChecksum:
      return "nmea_checksum";
    case FrameError::kNmeaNoChecksum:
      return "nmea_no_checksum";
    case FrameError::kNmeaBadHeader:
      return "nmea_bad_header";
    case FrameError::kNmeaTruncated:
      return "nmea_truncated";
    case FrameError::kNmeaTooLong:
      return "nmea_too_long";
    case FrameError::kOem7AsciiCrc:
      return "oem7_ascii_crc";
    case FrameError::kOem7AsciiMalformed:
      return "oem7_ascii_malformed";
    case FrameError::kOem7BinaryCrc:
      return "oem7_binary_crc";
    case FrameError::kOem7BinaryBadLength:
      return "oem7_binary_bad_length";
    case FrameError::kCount:
      break;
  }
  return "?";
}

std::uint64_t FramerStats::error_total() const {
  return std::accumulate(errors.begin(), errors.end(), std::uint64_t{0});
}
std::uint64_t FramerStats::frame_total() const {
  return std::accumulate(frames.begin(), frames.end(), std::uint64_t{0});
}

std::uint8_t nmea_checksum(std::string_view body) {
  std::uint8_t sum = 0;
  for (const char c : body) sum ^= static_cast<std::uint8_t>(c);
  return sum;
}

std::uint32_t oem7_crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc) {
  static const auto table = make_crc_table();
  for (const std::uint8_t b : bytes) crc = (crc >> 8) ^ table[(crc ^ b) & 0xFFU];
  return crc;
}

void Framer::feed(std::span<const std::uint8_t> bytes, const FrameHandler& on_frame,
                  const ErrorHandler& on_error) {
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
  while (begin_ < buffer_.size() && step(on_frame, on_error) == Step::kProgress) {
  }
  if (begin_ == buffer_.size()) {
    buffer_.clear();
    begin_ = 0;
  } else if (begin_ > 4096 || begin_ * 2 > buffer_.size()) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(begin_));
    begin_ = 0;
  }
}

void Framer::finish(const FrameHandler& on_frame, const ErrorHandler& on_error) {
  while (buffered() > 0) {
    if (step(on_frame, on_error) == Step::kProgress) continue;
    if (buffered() == 0) break;
    // A frame still waiting for bytes that will never come.
    const std::uint8_t first = buffer_[begin_];
    if (first == '$' || first == '!') {
      reject(FrameError::kNmeaTruncated, buffered(), 1, on_error);
    } else if (first == '#' || first == '%') {
      reject(FrameError::kOem7AsciiMalformed, buffered(), 1, on_error);
    } else if (first == kBinarySync0 && buffered() >= 3) {
      reject(FrameError::kOem7BinaryBadLength, buffered(), 1, on_error);
    } else {
      stats_.skipped_bytes += buffered();
      break;
    }
  }
  buffer_.clear();
  begin_ = 0;
}

void Framer::finish(const ErrorHandler& on_error) {
  finish([](const Frame&) {}, on_error);
}

void Framer::reject(FrameError error, std::size_t context_bytes, std::size_t skip,
                    const ErrorHandler& on_error) {
  ++stats_.errors[static_cast<std::size_t>(error)];
  if (on_error) {
    const auto n = std::min<std::size_t>(context_bytes, 80);
    on_error(error, {reinterpret_cast<const char*>(buffer_.data() + begin_), n});
  }
  begin_ += skip;
}

Framer::Step Framer::step(const FrameHandler& on_frame, const ErrorHandler& on_error) {
  // Skip to the next byte that can start a frame.
  const std::uint8_t* data = buffer_.data();
  std::size_t i = begin_;
  while (i < buffer_.size() && !is_line_sync(data[i]) && data[i] != kBinarySync0) ++i;
  stats_.skipped_bytes += i - begin_;
  begin_ = i;
  if (begin_ == buffer_.size()) return Step::kNeedMore;
  if (data[begin_] == kBinarySync0) return binary(on_frame, on_error);
  return line(static_cast<char>(data[begin_]), on_frame, on_error);
}

Framer::Step Framer::line(char sync, const FrameHandler& on_frame, const ErrorHandler& on_error) {
  const bool nmea = sync == '$' || sync == '!';
  const std::uint8_t* data = buffer_.data();
  const std::size_t max_bytes = nmea ? options_.max_line_bytes : options_.max_ascii_bytes;
  const std::size_t limit = std::min(buffer_.size(), begin_ + max_bytes);
  std::size_t end = begin_ + 1;
  bool have_comma = false;
  for (; end < limit; ++end) {
    const std::uint8_t c = data[end];
    if (c == '\r' || c == '\n') break;
    if (c == ',' || c == ';') have_comma = true;
    if (is_line_sync(c) || !is_printable(c)) {
      // Cut line. Before the first field separator it was only noise that looked like a sync
      // (binary data often holds '$' or '#'): skip quietly instead of counting an error.
      if (!have_comma) {
        ++stats_.skipped_bytes;
        ++begin_;
        return Step::kProgress;
      }
      reject(nmea ? FrameError::kNmeaTruncated : FrameError::kOem7AsciiMalformed, end - begin_,
             end - begin_, on_error);
      return Step::kProgress;
    }
  }
  if (end == limit) {
    if (limit < begin_ + max_bytes) return Step::kNeedMore;
    reject(nmea ? FrameError::kNmeaTooLong : FrameError::kOem7AsciiMalformed, end - begin_, 1,
           on_error);
    return Step::kProgress;
  }
  const std::string_view text(reinterpret_cast<const char*>(data + begin_), end - begin_);
  const std::size_t line_bytes = end - begin_;
  const auto star = text.rfind('*');
  if (nmea) {
    const auto comma = text.find(',');
    const auto address =
        text.substr(1, (comma == std::string_view::npos ? text.size() : comma) - 1);
    if (star == std::string_view::npos) {
      reject(FrameError::kNmeaNoChecksum, line_bytes, line_bytes, on_error);
      return Step::kProgress;
    }
    const auto digits = text.substr(star + 1);
    const int hi = digits.size() == 2 ? hex_value(digits[0]) : -1;
    const int lo = digits.size() == 2 ? hex_value(digits[1]) : -1;
    if (hi < 0 || lo < 0 || nmea_checksum(text.substr(1, star - 1)) != hi * 16 + lo) {
      reject(FrameError::kNmeaChecksum, line_bytes, line_bytes, on_error);
      return Step::kProgress;
    }
    if (!valid_nmea_address(
            address.substr(0, std::min<std::size_t>(address.find('*'), address.size())))) {
      reject(FrameError::kNmeaBadHeader, line_bytes, line_bytes, on_error);
      return Step::kProgress;
    }
    ++stats_.frames[static_cast<std::size_t>(FrameKind::kNmea)];
    on_frame(Frame{FrameKind::kNmea, {data + begin_, line_bytes}});
    begin_ = end;
    return Step::kProgress;
  }
  // OEM7 ASCII: "#HEADER;BODY*xxxxxxxx", CRC-32 over the bytes between sync and '*'.
  std::uint32_t expected = 0;
  bool digits_ok = star != std::string_view::npos && text.size() - star - 1 == 8 &&
                   text.find(';') != std::string_view::npos && text.find(';') < star;
  if (digits_ok) {
    for (const char c : text.substr(star + 1)) {
      const int v = hex_value(c);
      if (v < 0) {
        digits_ok = false;
        break;
      }
      expected = expected << 4 | static_cast<std::uint32_t>(v);
    }
  }
  if (!digits_ok) {
    reject(FrameError::kOem7AsciiMalformed, line_bytes, line_bytes, on_error);
    return Step::kProgress;
  }
  if (oem7_crc32({data + begin_ + 1, star - 1}) != expected) {
    reject(FrameError::kOem7AsciiCrc, line_bytes, line_bytes, on_error);
    return Step::kProgress;
  }
  const auto kind = sync == '#' ? FrameKind::kOem7Ascii : FrameKind::kOem7ShortAscii;
  ++stats_.frames[static_cast<std::size_t>(kind)];
  on_frame(Frame{kind, {data + begin_, line_bytes}});
  begin_ = end;
  return Step::kProgress;
}

Framer::Step Framer::binary(const FrameHandler& on_frame, const ErrorHandler& on_error) {
  const std::uint8_t* p = buffer_.data() + begin_;
  const std::size_t have = buffer_.size() - begin_;
  if (have < 3) return Step::kNeedMore;
  if (p[1] != kBinarySync1 || (p[2] != kLongHeader && p[2] != kShortHeader)) {
    ++stats_.skipped_bytes;
    ++begin_;
    return Step::kProgress;
  }
  const bool is_long = p[2] == kLongHeader;
  std::size_t header_bytes = kShortHeaderBytes;
  std::size_t body_bytes = 0;
  if (is_long) {
    if (have < 10) return Step::kNeedMore;
    header_bytes = p[3];
    body_bytes = static_cast<std::size_t>(p[8]) | static_cast<std::size_t>(p[9]) << 8;
    if (header_bytes < 10) {
      reject(FrameError::kOem7BinaryBadLength, have, 1, on_error);
      return Step::kProgress;
    }
  } else {
    if (have < 4) return Step::kNeedMore;
    body_bytes = p[3];
  }
  const std::size_t total = header_bytes + body_bytes + kCrcBytes;
  if (total > options_.max_binary_bytes) {
    reject(FrameError::kOem7BinaryBadLength, std::min(have, header_bytes), 1, on_error);
    return Step::kProgress;
  }
  if (have < total) return Step::kNeedMore;
  if (oem7_crc32({p, total - kCrcBytes}) != read_u32_le(p + total - kCrcBytes)) {
    // A false sync inside damage: resume one byte later so a real frame inside is found.
    reject(FrameError::kOem7BinaryCrc, std::min<std::size_t>(total, 32), 1, on_error);
    return Step::kProgress;
  }
  const auto kind = is_long ? FrameKind::kOem7Binary : FrameKind::kOem7ShortBinary;
  ++stats_.frames[static_cast<std::size_t>(kind)];
  on_frame(Frame{kind, {p, total}});
  begin_ += total;
  return Step::kProgress;
}

}  // namespace zeus::gnss
