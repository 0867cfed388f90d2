// vbus cost against the raw kernel primitive it is built on (an AF_UNIX SEQPACKET socketpair,
// same 88-byte record), measured in the same run:
//   *RoundTrip    one frame there and back through an echo thread (latency = half of it)
//   *Throughput   one sender -> N receiver threads, flow-controlled so nothing is dropped
#include <benchmark/benchmark.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <thread>
#include <vector>

#include "zeus/can/open_bus.hpp"

namespace {

using namespace std::chrono_literals;
using zeus::can::CanFrame;
using zeus::can::open_bus;

constexpr std::size_t kRecordBytes = 88;  // sizeof the vbus wire record

// A private bus directory per process, removed at exit.
struct BusDir {
  BusDir() {
    std::string pattern = "/tmp/zeus-bench-can.XXXXXX";
    path = ::mkdtemp(pattern.data());
    ::setenv("ZEUS_VBUS_DIR", path.c_str(), 1);
  }
  ~BusDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string path;
};
BusDir g_dir;

CanFrame bench_frame(std::uint32_t seq) {
  CanFrame f;
  f.id = 0x123;
  f.len = 8;
  for (int b = 0; b < 4; ++b) f.data[b] = static_cast<std::uint8_t>(seq >> (8 * b));
  return f;
}

void BM_SocketpairRoundTrip(benchmark::State& state) {
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_SEQPACKET, 0, fds) != 0) {
    state.SkipWithError("socketpair failed");
    return;
  }
  std::thread echo([fd = fds[1]] {
    char buffer[128];
    for (;;) {
      const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
      if (n <= 0 || ::send(fd, buffer, static_cast<std::size_t>(n), 0) != n) return;
    }
  });
  char record[kRecordBytes] = {1};
  char reply[128];
  for (auto _ : state) {
    if (::send(fds[0], record, sizeof record, 0) != static_cast<ssize_t>(sizeof record) ||
        ::recv(fds[0], reply, sizeof reply, 0) <= 0) {
      state.SkipWithError("socketpair I/O failed");
      break;
    }
  }
  ::shutdown(fds[0], SHUT_RDWR);
  echo.join();
  ::close(fds[0]);
  ::close(fds[1]);
}
BENCHMARK(BM_SocketpairRoundTrip)->UseRealTime();

void BM_VbusRoundTrip(benchmark::State& state) {
  auto a = open_bus("vbus:bench-rtt");
  auto b = open_bus("vbus:bench-rtt");
  std::atomic<bool> stop{false};
  std::thread echo([&] {
    while (!stop) {
      if (auto f = b->receive(20ms)) (void)b->send(*f);
    }
  });
  std::uint32_t seq = 0;
  // Warm-up: both connections established before timing starts.
  while (!a->receive(0ns)) {
    (void)a->send(bench_frame(seq));
    std::this_thread::sleep_for(1ms);
  }
  while (a->receive(50ms)) {
  }
  for (auto _ : state) {
    (void)a->send(bench_frame(++seq));
    if (!a->receive(1s)) {
      state.SkipWithError("echo lost");
      break;
    }
  }
  stop = true;
  echo.join();
}
BENCHMARK(BM_VbusRoundTrip)->UseRealTime();

void BM_SocketpairThroughput(benchmark::State& state) {
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_SEQPACKET, 0, fds) != 0) {
    state.SkipWithError("socketpair failed");
    return;
  }
  std::atomic<std::uint64_t> received{0};
  std::thread reader([&, fd = fds[1]] {
    char buffer[128];
    while (::recv(fd, buffer, sizeof buffer, 0) > 0)
      received.fetch_add(1, std::memory_order_relaxed);
  });
  char record[kRecordBytes] = {1};
  std::uint64_t sent = 0;
  for (auto _ : state) {
    for (int i = 0; i < 1000; ++i) {
      while (sent - received.load(std::memory_order_relaxed) > 256) std::this_thread::yield();
      (void)::send(fds[0], record, sizeof record, 0);
      ++sent;
    }
  }
  while (received.load() < sent) std::this_thread::yield();
  ::shutdown(fds[0], SHUT_RDWR);
  reader.join();
  ::close(fds[0]);
  ::close(fds[1]);
  state.SetItemsProcessed(static_cast<std::int64_t>(sent));
}
BENCHMARK(BM_SocketpairThroughput)->UseRealTime();

// One sender, N receiving nodes; items = frames sent (each delivered to all N).
void BM_VbusThroughput(benchmark::State& state) {
  const auto receivers = static_cast<std::size_t>(state.range(0));
  auto tx = open_bus("vbus:bench-tp");
  std::vector<std::unique_ptr<zeus::can::CanBus>> rx;
  for (std::size_t i = 0; i < receivers; ++i) rx.push_back(open_bus("vbus:bench-tp"));
  std::vector<std::atomic<std::uint64_t>> counts(receivers);
  std::atomic<bool> stop{false};
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < receivers; ++i) {
    threads.emplace_back([&, i] {
      while (!stop) {
        if (rx[i]->receive(20ms)) counts[i].fetch_add(1, std::memory_order_relaxed);
      }
    });
  }
  const auto slowest = [&] {
    std::uint64_t low = UINT64_MAX;
    for (auto& c : counts) low = std::min(low, c.load(std::memory_order_relaxed));
    return low;
  };
  // Warm-up until every receiver hears the sender.
  std::uint64_t sent = 0;
  while (slowest() == 0) {
    (void)tx->send(bench_frame(0));
    ++sent;
    std::this_thread::sleep_for(1ms);
  }
  const std::uint64_t warm = sent;
  for (auto _ : state) {
    for (int i = 0; i < 1000; ++i) {
      while (sent + 1 > slowest() + 256) std::this_thread::yield();
      (void)tx->send(bench_frame(static_cast<std::uint32_t>(sent)));
      ++sent;
    }
  }
  const auto drain_until = std::chrono::steady_clock::now() + 2s;
  while (slowest() + tx->counters().peer_drops < sent - (warm - 1) &&
         std::chrono::steady_clock::now() < drain_until) {
    std::this_thread::yield();
  }
  stop = true;
  for (auto& t : threads) t.join();
  state.SetItemsProcessed(static_cast<std::int64_t>(sent - warm));
  state.counters["receivers"] = static_cast<double>(receivers);
  state.counters["peer_drops"] = static_cast<double>(tx->counters().peer_drops);
}
BENCHMARK(BM_VbusThroughput)->Arg(1)->Arg(2)->Arg(4)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
