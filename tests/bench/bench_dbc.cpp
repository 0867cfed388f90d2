// DBC codec and parser throughput: the plan-driven decode vs a naive bit-by-bit reference in
// the same run, on random payloads of the GM Global-A powertrain messages and of a
// multiplex-heavy file (cantools multiplex_2.dbc); parse speed of the daemon's start-up files.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "zeus/dbc/codec.hpp"
#include "zeus/dbc/parser.hpp"

namespace {

using namespace zeus::dbc;
namespace fs = std::filesystem;

fs::path corpus(const char* sub, const char* file) {
  return fs::path(ZEUS_SHARED_DATA) / "dbc" / sub / file;
}

struct Workload {
  std::optional<Database> db;
  std::vector<const Message*> messages;  // one entry per frame to decode
  std::vector<std::array<std::uint8_t, 64>> payloads;
  std::size_t signals_per_round = 0;
};

Workload make_workload(const fs::path& file) {
  Workload w;
  ParseOptions options;
  options.strict = false;
  ParseResult r = parse_file(file, options);
  if (!r) return w;
  w.db = std::move(*r.database);
  std::mt19937_64 rng(42);
  for (int copy = 0; copy < 16; ++copy) {
    for (const Message& m : w.db->messages) {
      if (m.signals.empty() || m.length == 0) continue;
      w.messages.push_back(&m);
      std::array<std::uint8_t, 64> p{};
      for (auto& b : p) b = static_cast<std::uint8_t>(rng());
      w.payloads.push_back(p);
    }
  }
  return w;
}

// Reference: walk every bit through the DBC numbering, as a straightforward decoder would.
double naive_decode(const Signal& s, const std::uint8_t* p) {
  std::uint64_t v = 0;
  std::uint32_t bit = s.start_bit;
  for (std::uint32_t k = 0; k < s.length; ++k) {
    const std::uint64_t b = (p[bit / 8] >> (bit % 8)) & 1U;
    if (s.byte_order == ByteOrder::kLittleEndian) {
      v |= b << k;
      ++bit;
    } else {
      v = (v << 1) | b;
      bit = bit % 8 == 0 ? bit + 15 : bit - 1;
    }
  }
  if (s.is_signed && s.length < 64 && ((v >> (s.length - 1)) & 1U) != 0) {
    v |= ~std::uint64_t{0} << s.length;
  }
  const double raw =
      s.is_signed ? static_cast<double>(static_cast<std::int64_t>(v)) : static_cast<double>(v);
  return raw * s.factor + s.offset;
}

std::uint64_t naive_raw(const Signal& s, const std::uint8_t* p) {
  std::uint64_t v = 0;
  std::uint32_t bit = s.start_bit;
  for (std::uint32_t k = 0; k < s.length; ++k) {
    const std::uint64_t b = (p[bit / 8] >> (bit % 8)) & 1U;
    if (s.byte_order == ByteOrder::kLittleEndian) {
      v |= b << k;
      ++bit;
    } else {
      v = (v << 1) | b;
      bit = bit % 8 == 0 ? bit + 15 : bit - 1;
    }
  }
  return v;
}

// Present when every multiplexor up the chain selects it (and the frame is long enough).
bool naive_present(const Message& m, const std::vector<int>& parent, std::size_t k,
                   const std::uint8_t* p) {
  if (m.plan().signals[k].needed_bytes > m.length) return false;
  const Signal& s = m.signals[k];
  if (!s.mux) return true;
  const int up = parent[k];
  if (up < 0 || !naive_present(m, parent, static_cast<std::size_t>(up), p)) return false;
  const std::uint64_t selector = naive_raw(m.signals[static_cast<std::size_t>(up)], p);
  for (const MuxRange& r : s.mux->ranges) {
    if (selector >= r.low && selector <= r.high) return true;
  }
  return false;
}

void report(benchmark::State& state, std::size_t frames, std::size_t signals) {
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.counters["signals/s"] =
      benchmark::Counter(static_cast<double>(signals), benchmark::Counter::kIsRate);
}

void run_fast(benchmark::State& state, const fs::path& file) {
  static std::map<fs::path, Workload> cache;
  auto it = cache.find(file);
  if (it == cache.end()) it = cache.emplace(file, make_workload(file)).first;
  const Workload& w = it->second;
  if (!w.db) {
    state.SkipWithError(("corpus file missing: " + file.string()).c_str());
    return;
  }
  std::array<DecodedSignal, 256> out{};
  std::size_t frames = 0, signals = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < w.messages.size(); ++i) {
      const Message& m = *w.messages[i];
      signals += decode(m, std::span<const std::uint8_t>(w.payloads[i].data(), m.length), out);
      benchmark::DoNotOptimize(out.data());
    }
    frames += w.messages.size();
  }
  report(state, frames, signals);
}

void run_naive(benchmark::State& state, const fs::path& file) {
  static std::map<fs::path, Workload> cache;
  auto it = cache.find(file);
  if (it == cache.end()) it = cache.emplace(file, make_workload(file)).first;
  const Workload& w = it->second;
  if (!w.db) {
    state.SkipWithError(("corpus file missing: " + file.string()).c_str());
    return;
  }
  // The reference evaluates multiplexing itself: a signal is decoded when its multiplexor's
  // naive raw value lies in one of its ranges (parents resolved by index up front).
  std::map<const Message*, std::vector<int>> parents;
  for (const Message* m : w.messages) {
    auto& p = parents[m];
    for (const Signal& s : m->signals) {
      const auto idx = s.mux ? m->signal_index(s.mux->multiplexor) : std::nullopt;
      p.push_back(idx ? static_cast<int>(*idx) : -1);
    }
  }
  std::array<double, 256> out{};
  std::size_t frames = 0, signals = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < w.messages.size(); ++i) {
      const Message& m = *w.messages[i];
      const std::vector<int>& parent = parents.at(&m);
      for (std::size_t k = 0; k < m.signals.size(); ++k) {
        if (!naive_present(m, parent, k, w.payloads[i].data())) continue;
        out[k] = naive_decode(m.signals[k], w.payloads[i].data());
        ++signals;
      }
      benchmark::DoNotOptimize(out.data());
    }
    frames += w.messages.size();
  }
  report(state, frames, signals);
}

void BM_DecodeGmPowertrain(benchmark::State& s) {
  run_fast(s, corpus("opendbc_gm", "gm_global_a_powertrain.dbc"));
}
void BM_NaiveGmPowertrain(benchmark::State& s) {
  run_naive(s, corpus("opendbc_gm", "gm_global_a_powertrain.dbc"));
}
void BM_DecodeMultiplexHeavy(benchmark::State& s) {
  run_fast(s, corpus("cantools", "multiplex_2.dbc"));
}
void BM_NaiveMultiplexHeavy(benchmark::State& s) {
  run_naive(s, corpus("cantools", "multiplex_2.dbc"));
}
BENCHMARK(BM_DecodeGmPowertrain);
BENCHMARK(BM_NaiveGmPowertrain);
BENCHMARK(BM_DecodeMultiplexHeavy);
BENCHMARK(BM_NaiveMultiplexHeavy);

void run_parse(benchmark::State& state, const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    state.SkipWithError(("corpus file missing: " + file.string()).c_str());
    return;
  }
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  std::size_t messages = 0;
  for (auto _ : state) {
    ParseResult r = parse_string(text);
    messages += r.ok() ? r.value().messages.size() : 0;
    benchmark::DoNotOptimize(r);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(text.size() * state.iterations()));
  state.counters["messages/s"] =
      benchmark::Counter(static_cast<double>(messages), benchmark::Counter::kIsRate);
}

void BM_ParseGmPowertrain(benchmark::State& s) {
  run_parse(s, corpus("opendbc_gm", "gm_global_a_powertrain.dbc"));
}
void BM_ParseVehicle(benchmark::State& s) {
  run_parse(s, corpus("cantools", "vehicle.dbc"));
}
void BM_ParseZeusDbw(benchmark::State& s) {
  run_parse(s, fs::path(ZEUS_SOURCE_DIR) / "dbc" / "zeus_dbw.dbc");
}
BENCHMARK(BM_ParseGmPowertrain);
BENCHMARK(BM_ParseVehicle);
BENCHMARK(BM_ParseZeusDbw);

}  // namespace

BENCHMARK_MAIN();
