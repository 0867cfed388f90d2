// Round trips through the zeus link types and QoS over Cyclone DDS on the loopback config, for
// comparison with ddsperf ping/pong on the same config (tests/bench/harness_dds.sh runs both):
//   command  16 B-class zeus Command, reliable keep-last 1 (the command QoS), 100 Hz
//   cloud    133k-point HDL-64 frame (2.1 MB PointCloud2), best-effort (sensor QoS), 10 Hz
//   image    1920x1200 rgb8 (6.9 MB Image), best-effort, 30 Hz
// The echo is a second process (this binary with --echo) that writes each sample straight
// back, as ddsperf pong does. Reported: p50/p99 round trip in us, and samples lost.
#include <benchmark/benchmark.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "zeus/interface/dds_config.hpp"
#include "zeus/interface/endpoint.hpp"
#include "zeus/interface/qos.hpp"
#include "zeus/interface/time.hpp"

namespace {

namespace itf = zeus::interface;
using Clock = std::chrono::steady_clock;

constexpr std::uint32_t kCloudPoints = 133'000;  // one HDL-64E revolution at 10 Hz
constexpr std::uint32_t kImageWidth = 1920, kImageHeight = 1200;

itf::DdsConfig dds() {
  return itf::DdsConfig{itf::domain_from_env(77), {}};
}

itf::QosPtr qos_for(bool reliable_command) {
  return reliable_command ? itf::command_reader_qos(itf::LinkTiming{}) : itf::sensor_reader_qos();
}
itf::QosPtr writer_qos_for(bool reliable_command) {
  return reliable_command ? itf::command_writer_qos(itf::LinkTiming{}) : itf::sensor_writer_qos();
}

// The echo process: every ping goes straight back on the pong topic.
template <class T>
struct Echo {
  Echo(dds_entity_t p, const std::string& name, bool command)
      : pong(p, "rt/bench/" + name + "_pong", writer_qos_for(command).get()),
        ping(p, "rt/bench/" + name + "_ping", qos_for(command).get(),
             itf::ReaderEvents{
                 [this] { ping.take([this](const T& s, auto&) { pong.write(s); }); }, {}, {}}) {
    ping.start();
  }
  itf::Writer<T> pong;
  itf::Reader<T> ping;
};

int run_echo() {
  itf::Entity participant(itf::create_participant(dds()));
  Echo<itf::Command> commands(participant.get(), "command", true);
  Echo<itf::PointCloud2> clouds(participant.get(), "cloud", false);
  Echo<itf::Image> images(participant.get(), "image", false);
  std::puts("echo ready");
  std::fflush(stdout);
  pause();  // until the benchmark kills us
  return 0;
}

pid_t g_echo = -1;

// The ping side: sample id in header.stamp.sec, send time kept here.
template <class T>
class RoundTrip {
 public:
  RoundTrip(dds_entity_t p, const std::string& name, bool command)
      : ping_(p, "rt/bench/" + name + "_ping", writer_qos_for(command).get()),
        pong_(p, "rt/bench/" + name + "_pong", qos_for(command).get(),
              itf::ReaderEvents{[this] { on_pong(); }, {}, {}}) {
    pong_.start();
  }

  bool wait_matched(std::chrono::seconds timeout) {
    const auto end = Clock::now() + timeout;
    while (Clock::now() < end) {
      if (ping_.matched_readers() > 0 && pong_.matched_writers() > 0) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }

  // Sends `count` samples at `rate_hz`; returns round trips (us) and the number lost.
  std::pair<std::vector<double>, int> run(T& sample, int count, double rate_hz) {
    {
      std::lock_guard lock(mutex_);
      sent_.clear();
      rtt_us_.clear();
    }
    const auto period =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
    auto next = Clock::now();
    for (int i = 0; i < count; ++i) {
      sample.header.stamp.sec = i;
      {
        std::lock_guard lock(mutex_);
        sent_[i] = Clock::now();
      }
      ping_.write(sample);
      next += period;
      std::this_thread::sleep_until(next);
    }
    std::unique_lock lock(mutex_);
    done_.wait_for(lock, std::chrono::seconds(1), [&] { return rtt_us_.size() >= sent_.size(); });
    return {rtt_us_, static_cast<int>(sent_.size() - rtt_us_.size())};
  }

 private:
  void on_pong() {
    const auto now = Clock::now();
    pong_.take([&](const T& s, auto&) {
      std::lock_guard lock(mutex_);
      const auto it = sent_.find(s.header.stamp.sec);
      if (it == sent_.end()) return;
      rtt_us_.push_back(std::chrono::duration<double, std::micro>(now - it->second).count());
      sent_.erase(it);
      sent_[-1 - static_cast<int>(rtt_us_.size())] = now;  // keeps sent_.size() == total
    });
    done_.notify_all();
  }

  itf::Writer<T> ping_;
  itf::Reader<T> pong_;
  std::mutex mutex_;
  std::condition_variable done_;
  std::map<int, Clock::time_point> sent_;
  std::vector<double> rtt_us_;
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return -1;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

template <class T>
void report(benchmark::State& state, RoundTrip<T>& rt, T& sample, int count, double rate_hz) {
  if (!rt.wait_matched(std::chrono::seconds(10))) {
    state.SkipWithError("echo process not matched");
    return;
  }
  rt.run(sample, std::min(count, 5), rate_hz);  // warm-up: discovery, buffers, page faults
  for (auto _ : state) {
    auto [rtts, lost] = rt.run(sample, count, rate_hz);
    state.SetIterationTime(percentile(rtts, 0.5) / 1e6);
    state.counters["p50_us"] = percentile(rtts, 0.5);
    state.counters["p99_us"] = percentile(rtts, 0.99);
    state.counters["lost"] = lost;
    state.counters["sent"] = count;
  }
}

struct Link {
  itf::Entity participant{itf::create_participant(dds())};
};
Link& link() {
  static Link l;
  return l;
}

void BM_CommandRoundTrip(benchmark::State& state) {
  static RoundTrip<itf::Command> rt(link().participant.get(), "command", true);
  itf::Command c{};
  char name[] = "bench";
  c.commander_name = name;
  c.header.frame_id = name;
  c.steer_rad = 0.1;
  report(state, rt, c, 500, 100.0);
}

void BM_CloudRoundTrip(benchmark::State& state) {
  static RoundTrip<itf::PointCloud2> rt(link().participant.get(), "cloud", false);
  static std::vector<std::uint8_t> bytes(kCloudPoints * 16, 0x5a);
  char fx[] = "x", fy[] = "y", fz[] = "z", fi[] = "intensity", frame[] = "velodyne";
  itf::PointField fields[4] = {{fx, 0, 7, 1}, {fy, 4, 7, 1}, {fz, 8, 7, 1}, {fi, 12, 7, 1}};
  itf::PointCloud2 cloud{};
  cloud.header.frame_id = frame;
  cloud.height = 1;
  cloud.width = kCloudPoints;
  itf::borrow(cloud.fields, fields, 4);
  cloud.point_step = 16;
  cloud.row_step = 16 * kCloudPoints;
  itf::borrow(cloud.data, bytes.data(), bytes.size());
  report(state, rt, cloud, 100, 10.0);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * 100 *
                          static_cast<std::int64_t>(bytes.size()));
}

void BM_ImageRoundTrip(benchmark::State& state) {
  static RoundTrip<itf::Image> rt(link().participant.get(), "image", false);
  static std::vector<std::uint8_t> pixels(std::size_t{kImageWidth} * kImageHeight * 3, 0x33);
  char rgb8[] = "rgb8", frame[] = "camera";
  itf::Image image{};
  image.header.frame_id = frame;
  image.width = kImageWidth;
  image.height = kImageHeight;
  image.encoding = rgb8;
  image.step = kImageWidth * 3;
  itf::borrow(image.data, pixels.data(), pixels.size());
  report(state, rt, image, 150, 30.0);
}

BENCHMARK(BM_CommandRoundTrip)->Iterations(1)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CloudRoundTrip)->Iterations(1)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ImageRoundTrip)->Iterations(1)->UseManualTime()->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--echo") == 0) return run_echo();
  if (argc > 1 && std::strcmp(argv[1], "--print-config") == 0) {
    std::puts(itf::loopback_config_xml().c_str());
    return 0;
  }
  g_echo = fork();
  if (g_echo == 0) {
    execl("/proc/self/exe", argv[0], "--echo", static_cast<char*>(nullptr));
    _exit(127);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  kill(g_echo, SIGTERM);
  waitpid(g_echo, nullptr, 0);
  return 0;
}
