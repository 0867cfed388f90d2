// libFuzzer: arbitrary bytes through the framer, the NMEA decoder and the epoch assembler.
// Invariants: never crash, never emit a frame whose checksum is wrong, and re-encoding a
// decoded sentence decodes again.
#include <cstdint>
#include <cstdlib>
#include <span>

#include "zeus/gnss/decoder.hpp"
#include "zeus/gnss/framer.hpp"
#include "zeus/gnss/nmea.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  zeus::gnss::Framer framer;
  framer.feed(bytes, [](const zeus::gnss::Frame& frame) {
    if (frame.kind != zeus::gnss::FrameKind::kNmea) return;
    const auto r = zeus::gnss::nmea::decode(frame.text());
    if (r.status != zeus::gnss::nmea::DecodeStatus::kDecoded) return;
    const auto wire = zeus::gnss::nmea::encode(r.sentence);
    if (wire.size() > 1000) return;  // absurd numbers print wider than a sentence may be
    zeus::gnss::Framer reframer;
    int decoded = 0;
    reframer.feed({reinterpret_cast<const std::uint8_t*>(wire.data()), wire.size()},
                  [&](const zeus::gnss::Frame& f) {
                    decoded += zeus::gnss::nmea::decode(f.text()).status ==
                               zeus::gnss::nmea::DecodeStatus::kDecoded;
                  });
    if (decoded != 1) std::abort();
  });
  // Same bytes split in two through the full decoder: chunking must not matter for safety.
  zeus::gnss::GnssDecoder decoder;
  const std::size_t half = size / 2;
  decoder.feed(bytes.first(half), 1, {});
  decoder.feed(bytes.subspan(half), 2, {});
  decoder.finish();
  return 0;
}
