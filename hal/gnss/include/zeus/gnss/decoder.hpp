// Bytes in, samples out: the framer, the NMEA and OEM7 decoders and the assemblers in one
// pure object (no I/O, no threads, time passed in). What GnssDriver runs and fuzzers hammer.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>

#include "zeus/gnss/framer.hpp"
#include "zeus/gnss/nmea_assembler.hpp"
#include "zeus/gnss/oem7_converter.hpp"
#include "zeus/gnss/types.hpp"

namespace zeus::gnss {

struct DecoderOptions {
  FramerOptions framer;
  Oem7ConverterOptions oem7;
};

struct DecoderStats {
  FramerStats framer;
  std::uint64_t nmea_decoded = 0;
  std::uint64_t nmea_unsupported = 0;   // valid sentences of types we do not use (GSV kept)
  std::uint64_t nmea_field_errors = 0;  // checksum fine but a field malformed
  std::uint64_t oem7_decoded = 0;
  std::uint64_t oem7_unsupported = 0;  // valid CRC, unknown id: skipped by length
  std::uint64_t oem7_field_errors = 0;
  std::uint64_t samples = 0;
  std::string last_error;  // human readable, names the message and field
  std::uint64_t error_total() const {
    return framer.error_total() + nmea_field_errors + oem7_field_errors;
  }
};

class GnssDecoder {
 public:
  using Sink = std::function<void(const GnssSample&)>;
  explicit GnssDecoder(DecoderOptions options = {});

  // stamp_ns: host monotonic time these bytes arrived; samples completed by them carry it.
  void feed(std::span<const std::uint8_t> bytes, std::int64_t stamp_ns, const Sink& sink);
  // End of a finite input (file): a pending partial frame counts as truncated, frames behind
  // it are still decoded, and the last NMEA epoch is published to `sink`.
  void finish(const Sink& sink);
  void finish();
  const DecoderStats& stats() const;

 private:
  void on_frame(const Frame& frame);
  Framer framer_;
  NmeaAssembler nmea_;
  Oem7Converter oem7_;
  mutable DecoderStats stats_;
  std::int64_t stamp_ns_ = 0;
  const Sink* sink_ = nullptr;
};

}  // namespace zeus::gnss
