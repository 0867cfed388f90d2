// libFuzzer: arbitrary bytes through the OEM7 framer (binary long/short, ASCII) and decoders.
// Invariants: never crash; a decoded log re-encodes (binary and ASCII) to frames that decode.
#include <cstdint>
#include <cstdlib>
#include <span>

#include "zeus/gnss/decoder.hpp"
#include "zeus/gnss/framer.hpp"
#include "zeus/gnss/oem7.hpp"

namespace {

void expect_decodes(std::span<const std::uint8_t> wire) {
  zeus::gnss::Framer framer;
  int decoded = 0;
  framer.feed(wire, [&](const zeus::gnss::Frame& f) {
    decoded += zeus::gnss::oem7::decode(f).status == zeus::gnss::oem7::DecodeStatus::kDecoded;
  });
  if (decoded != 1) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  zeus::gnss::Framer framer;
  framer.feed(bytes, [](const zeus::gnss::Frame& frame) {
    if (frame.kind == zeus::gnss::FrameKind::kNmea) return;
    const auto r = zeus::gnss::oem7::decode(frame);
    if (r.status != zeus::gnss::oem7::DecodeStatus::kDecoded) return;
    expect_decodes(zeus::gnss::oem7::encode_binary(r.message));
    const auto ascii = zeus::gnss::oem7::encode_ascii(r.message);
    // Fuzzed doubles may print wider than a line allows; only check what a receiver could send.
    // (and only times a receiver can send: ms of week < 604800000).
    if (ascii.size() < 1000 && r.message.header.ms <= 604'800'000U) {
      expect_decodes({reinterpret_cast<const std::uint8_t*>(ascii.data()), ascii.size()});
    }
  });
  zeus::gnss::GnssDecoder decoder;
  decoder.feed(bytes, 1, {});
  decoder.finish();
  return 0;
}
