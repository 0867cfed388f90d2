// GNSS decode throughput, messages/s, each against a baseline over the same bytes measured in
// the same run: NMEA vs a bare checksum scan, OEM7 binary vs a bare CRC-32 pass.
#include <benchmark/benchmark.h>

#include <cstring>

#include "zeus/gnss/decoder.hpp"
#include "zeus/gnss/framer.hpp"
#include "zeus/gnss_sim/emitter.hpp"
#include "zeus/gnss_sim/trajectory.hpp"

namespace {

struct Stream {
  std::vector<std::uint8_t> bytes;
  std::size_t messages = 0;
};

// 1000 epochs along a circle, exactly what zeus-gnss-sim sends.
Stream make_stream(zeus::gnss_sim::WireProtocol protocol) {
  zeus::gnss_sim::EmitterOptions options;
  options.protocol = protocol;
  zeus::gnss_sim::Emitter emitter(options);
  const auto path = zeus::gnss_sim::make_circle({}, 20.0, 5.0);
  Stream s;
  const std::int64_t utc0 = 1'765'000'000'000'000'000;
  for (int k = 0; k < 1000; ++k) {
    const auto epoch = emitter.epoch(path->at(k * 0.1), utc0 + k * 100'000'000LL);
    s.bytes.insert(s.bytes.end(), epoch.begin(), epoch.end());
  }
  zeus::gnss::Framer framer;
  framer.feed(s.bytes, [&](const zeus::gnss::Frame&) { ++s.messages; });
  return s;
}

const Stream& nmea() {
  static const Stream s = make_stream(zeus::gnss_sim::WireProtocol::kNmea);
  return s;
}
const Stream& oem7_binary() {
  static const Stream s = make_stream(zeus::gnss_sim::WireProtocol::kOem7Binary);
  return s;
}
const Stream& oem7_ascii() {
  static const Stream s = make_stream(zeus::gnss_sim::WireProtocol::kOem7Ascii);
  return s;
}

void decode(benchmark::State& state, const Stream& s) {
  std::size_t samples = 0;
  for (auto _ : state) {
    zeus::gnss::GnssDecoder decoder;
    decoder.feed(s.bytes, 1, [&](const zeus::gnss::GnssSample&) { ++samples; });
    benchmark::DoNotOptimize(samples);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * s.messages));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * s.bytes.size()));
}

void BM_NmeaDecode(benchmark::State& state) {
  decode(state, nmea());
}
void BM_Oem7BinaryDecode(benchmark::State& state) {
  decode(state, oem7_binary());
}
void BM_Oem7AsciiDecode(benchmark::State& state) {
  decode(state, oem7_ascii());
}

// Baseline: find each '$'...'*' with memchr and XOR the bytes between. No validation, no fields.
void BM_NmeaChecksumScanBaseline(benchmark::State& state) {
  const auto& s = nmea();
  for (auto _ : state) {
    unsigned sum = 0;
    const std::uint8_t* p = s.bytes.data();
    const std::uint8_t* end = p + s.bytes.size();
    while ((p = static_cast<const std::uint8_t*>(std::memchr(p, '$', end - p))) != nullptr) {
      const auto* star = static_cast<const std::uint8_t*>(std::memchr(p, '*', end - p));
      if (star == nullptr) break;
      std::uint8_t x = 0;
      for (const std::uint8_t* q = p + 1; q < star; ++q) x ^= *q;
      sum += x;
      p = star;
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * s.messages));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * s.bytes.size()));
}

// Baseline: one CRC-32 pass over all the bytes (the least any OEM7 decoder must do).
void BM_Oem7CrcBaseline(benchmark::State& state) {
  const auto& s = oem7_binary();
  for (auto _ : state) {
    benchmark::DoNotOptimize(zeus::gnss::oem7_crc32(s.bytes));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * s.messages));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * s.bytes.size()));
}

BENCHMARK(BM_NmeaChecksumScanBaseline);
BENCHMARK(BM_NmeaDecode);
BENCHMARK(BM_Oem7CrcBaseline);
BENCHMARK(BM_Oem7BinaryDecode);
BENCHMARK(BM_Oem7AsciiDecode);

}  // namespace

BENCHMARK_MAIN();
