// Splits a receiver's byte stream into frames: NMEA sentences ($/!...*hh), NovAtel OEM7
// ASCII (#...*crc32, %...*crc32) and binary (AA 44 12 long / AA 44 13 short header + CRC-32).
// Receivers mix them on one port, so one framer handles all. Every frame it hands out has a
// verified checksum; damage is counted by kind and the scan resumes one byte after the bad
// sync, so every valid frame after garbage or a cut line is recovered.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string_view>
#include <vector>

namespace zeus::gnss {

enum class FrameKind : std::uint8_t {
  kNmea,             // "$GPGGA,...*hh" without the line end
  kOem7Ascii,        // "#BESTPOSA,...*xxxxxxxx"
  kOem7ShortAscii,   // "%INSPVASA,...*xxxxxxxx"
  kOem7Binary,       // AA 44 12, header, body, CRC
  kOem7ShortBinary,  // AA 44 13, header, body, CRC
};

enum class FrameError : std::uint8_t {
  kNmeaChecksum,    // "*hh" did not match
  kNmeaNoChecksum,  // line ended without "*hh"
  kNmeaBadHeader,   // address field not 2..6 upper-case letters/digits
  kNmeaTruncated,   // a new sync or a binary byte arrived before the line end
  kNmeaTooLong,     // no line end within max_line_bytes
  kOem7AsciiCrc,
  kOem7AsciiMalformed,  // no ';' header separator, bad CRC digits, truncated
  kOem7BinaryCrc,
  kOem7BinaryBadLength,  // header length field impossible
  kCount,
};
const char* to_string(FrameError error);

struct FramerStats {
  std::array<std::uint64_t, static_cast<std::size_t>(FrameError::kCount)> errors{};
  std::array<std::uint64_t, 5> frames{};  // by FrameKind
  std::uint64_t skipped_bytes = 0;        // bytes outside any frame (other protocols, noise)
  std::uint64_t error_total() const;
  std::uint64_t frame_total() const;
  std::uint64_t error(FrameError e) const { return errors[static_cast<std::size_t>(e)]; }
  std::uint64_t frame(FrameKind k) const { return frames[static_cast<std::size_t>(k)]; }
};

struct Frame {
  FrameKind kind;
  std::span<const std::uint8_t> bytes;  // valid only during the callback
  std::string_view text() const {
    return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
  }
};

struct FramerOptions {
  std::size_t max_line_bytes = 1024;        // NMEA sentence limit (the standard says 82)
  std::size_t max_ascii_bytes = 32 * 1024;  // OEM7 ASCII logs (RANGEA runs to kilobytes)
  // OEM7 binary frame limit: the longest real log (RANGE with 512 observations of 44 bytes,
  // header and CRC, about 22.6 kB), so a corrupt length field holds back the frames behind it
  // for at most that many bytes before the scan resynchronises.
  std::size_t max_binary_bytes = 24 * 1024;
};

class Framer {
 public:
  using FrameHandler = std::function<void(const Frame&)>;
  using ErrorHandler = std::function<void(FrameError, std::string_view context)>;

  explicit Framer(FramerOptions options = {}) : options_(options) {}

  // Appends bytes and calls on_frame for every complete, checksum-valid frame, on_error for
  // every rejected one (context: the first bytes of the damaged frame).
  void feed(std::span<const std::uint8_t> bytes, const FrameHandler& on_frame,
            const ErrorHandler& on_error = {});
  // End of input: a pending partial frame is counted as truncated and the bytes after its sync
  // are scanned again, so frames behind a corrupt length field are still handed out.
  void finish(const FrameHandler& on_frame, const ErrorHandler& on_error = {});
  void finish(const ErrorHandler& on_error = {});
  const FramerStats& stats() const { return stats_; }
  std::size_t buffered() const { return buffer_.size() - begin_; }

 private:
  enum class Step { kNeedMore, kProgress };
  Step step(const FrameHandler& on_frame, const ErrorHandler& on_error);
  Step line(char sync, const FrameHandler& on_frame, const ErrorHandler& on_error);
  Step binary(const FrameHandler& on_frame, const ErrorHandler& on_error);
  void reject(FrameError error, std::size_t context_bytes, std::size_t skip,
              const ErrorHandler& on_error);

  FramerOptions options_;
  std::vector<std::uint8_t> buffer_;
  std::size_t begin_ = 0;
  FramerStats stats_;
};

// NMEA checksum: XOR of the bytes between '$' and '*'.
std::uint8_t nmea_checksum(std::string_view body);
// NovAtel CRC-32 (reflected 0xEDB88320, initial 0, no final XOR).
std::uint32_t oem7_crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc = 0);

}  // namespace zeus::gnss
