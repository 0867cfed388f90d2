// Round trips through the zeus link types and QoS over Cyclone DDS on the loopback config, for
// comparison with ddsperf ping/pong on the same config (tests/bench/harness_dds.sh runs both):
//   command       zeus Command (~100 B), the command QoS (reliable keep-last 1, deadline,
//                 manual-by-participant liveliness), 100 Hz; also one way: the echo stamps its
//                 receipt time (CLOCK_MONOTONIC, shared by both processes) into the reply
//   command_bare  the same type with plain reliable keep-last 1 (ddsperf's ping/pong QoS), to
//                 separate what the type costs from what deadline and liveliness cost
//   command_qos_interleaved  plain, deadline only, liveliness only and the command QoS taking
//                 turns sample by sample in one run (the fair A/B on a shared machine)
//   cloud         133k-point HDL-64 frame (2.1 MB PointCloud2), best-effort (sensor QoS), 10 Hz
//   image         1920x1200 rgb8 (6.9 MB Image), best-effort, 30 Hz
//   cloud/image secured  the same two under each sensor protection the governance offers
//                 (none / sign / encrypt: `zeusctl keys issue --sensors`, docs/security.md), on
//                 the sensor topics' names (rt/zeus/lidar/..., rt/zeus/camera/...) so the
//                 governance's sensor rule applies; each side holds an identity made for the
//                 run (keys::init / keys::issue), with permissions granting the bench topics.
//                 Each protection runs on a domain of its own (the base domain + 1, 2, 3) with
//                 its own echo process, since participants of different governances never match
// The echo is a second process (this binary with --echo) that writes each sample straight
// back, as ddsperf pong does. Reported: p50/p99 round trip in us, and samples lost. With
// ZEUS_BENCH_SAMPLES_DIR set, every sample goes to DIR/<name>.txt ("send_s rtt_us oneway_us"),
// so the harness can cut it into 1 s windows exactly as ddsperf reports; ZEUS_BENCH_COUNT_SCALE
// runs a fraction of the samples (for rounds interleaved with ddsperf).
// A round trip runs from just before dds_write of the ping to the pong deserialised in the
// pinging process, as in ddsperf; but ddsperf *prints* half of it (round trip / 2, its
// latency estimate), so its printed numbers are doubled before being compared with these.
#include <benchmark/benchmark.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "zeus/interface/dds_config.hpp"
#include "zeus/interface/endpoint.hpp"
#include "zeus/interface/keys.hpp"
#include "zeus/interface/qos.hpp"
#include "zeus/interface/security.hpp"
#include "zeus/interface/text.hpp"
#include "zeus/interface/time.hpp"

namespace {

namespace itf = zeus::interface;
namespace keys = zeus::interface::keys;
using Clock = std::chrono::steady_clock;

constexpr std::uint32_t kCloudPoints = 133'000;  // one HDL-64E revolution at 10 Hz
constexpr std::uint32_t kImageWidth = 1920, kImageHeight = 1200;

itf::DdsConfig dds() {
  return itf::DdsConfig{itf::domain_from_env(77), {}, {}};
}

enum class Qos { kCommand, kBareReliable, kDeadlineOnly, kLivelinessOnly, kSensor };

itf::QosPtr bare_reliable_qos() {
  itf::QosPtr q(dds_create_qos());
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, DDS_MSECS(10));
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
  return q;
}
// Plain reliable plus one of the command QoS's two extras, to tell which one costs.
itf::QosPtr one_extra_qos(Qos kind, dds_duration_t lease) {
  itf::QosPtr q = bare_reliable_qos();
  const itf::LinkTiming timing;
  if (kind == Qos::kDeadlineOnly) dds_qset_deadline(q.get(), timing.command_deadline_ns);
  if (kind == Qos::kLivelinessOnly) {
    dds_qset_liveliness(q.get(), DDS_LIVELINESS_MANUAL_BY_PARTICIPANT, lease);
  }
  return q;
}
enum class Side { kReader, kWriter };
itf::QosPtr qos_for(Qos kind, Side side) {
  const bool writer = side == Side::kWriter;
  const itf::LinkTiming timing;
  switch (kind) {
    case Qos::kCommand:
      return writer ? itf::command_writer_qos(timing) : itf::command_reader_qos(timing);
    case Qos::kBareReliable:
      return bare_reliable_qos();
    case Qos::kDeadlineOnly:
    case Qos::kLivelinessOnly:
      return one_extra_qos(kind, writer ? timing.liveliness_lease_ns : timing.max_client_lease_ns);
    case Qos::kSensor:
      break;
  }
  return writer ? itf::sensor_writer_qos() : itf::sensor_reader_qos();
}

std::int64_t monotonic_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

// Commands carry the echo's receipt time back in sequence_number; sensor samples go back as is.
template <class T>
void stamp_receipt(T&, std::int64_t) {}
template <>
void stamp_receipt(itf::Command& c, std::int64_t now_ns) {
  c.sequence_number = static_cast<std::uint64_t>(now_ns);
}
template <class T>
std::int64_t receipt_of(const T&) {
  return 0;
}
template <>
std::int64_t receipt_of(const itf::Command& c) {
  return static_cast<std::int64_t>(c.sequence_number);
}

// The echo process: every ping goes straight back on the pong topic.
template <class T>
struct Echo {
  Echo(dds_entity_t p, const std::string& topic, Qos qos)
      : pong(p, topic + "_pong", qos_for(qos, Side::kWriter).get()),
        ping(p, topic + "_ping", qos_for(qos, Side::kReader).get(),
             itf::ReaderEvents{
                 [this] { ping.take([this](const T& s, auto&) { echo(s); }); }, {}, {}}) {
    ping.start();
  }
  void echo(const T& sample) {
    if constexpr (std::is_same_v<T, itf::Command>) {
      T copy = sample;  // shallow: the strings stay Cyclone's loan for this call
      stamp_receipt(copy, monotonic_ns());
      pong.write(copy);
    } else {
      pong.write(sample);
    }
  }
  itf::Writer<T> pong;
  itf::Reader<T> ping;
};

std::string bench_topic(const std::string& name) {
  return "rt/bench/" + name;
}

int run_echo() {
  itf::Entity participant(itf::create_participant(dds()));
  Echo<itf::Command> commands(participant.get(), bench_topic("command"), Qos::kCommand);
  Echo<itf::Command> bare(participant.get(), bench_topic("command_bare"), Qos::kBareReliable);
  Echo<itf::Command> plain_ab(participant.get(), bench_topic("command_plain_ab"),
                              Qos::kBareReliable);
  Echo<itf::Command> deadline_ab(participant.get(), bench_topic("command_deadline_ab"),
                                 Qos::kDeadlineOnly);
  Echo<itf::Command> liveliness_ab(participant.get(), bench_topic("command_liveliness_ab"),
                                   Qos::kLivelinessOnly);
  Echo<itf::Command> command_ab(participant.get(), bench_topic("command_command_ab"),
                                Qos::kCommand);
  Echo<itf::PointCloud2> clouds(participant.get(), bench_topic("cloud"), Qos::kSensor);
  Echo<itf::Image> images(participant.get(), bench_topic("image"), Qos::kSensor);
  std::puts("echo ready");
  std::fflush(stdout);
  pause();  // until the benchmark kills us
  return 0;
}

// The secured round trips: sensor-topic names, so the governance's sensor rule protects them.
constexpr const char* kSecuredCloudTopic = "rt/zeus/lidar/bench_cloud";
constexpr const char* kSecuredImageTopic = "rt/zeus/camera/bench_image";

std::uint32_t secured_domain(keys::Protection protection) {
  return dds().domain_id + 1 + static_cast<std::uint32_t>(protection);
}

std::string identity_name(const char* side, keys::Protection protection) {
  return std::string("bench_") + side + "_" + keys::to_string(protection);
}

// The echo of one protection's round trips (this binary with --secured-echo KEYS PROTECTION).
int run_secured_echo(const std::filesystem::path& keys_dir, const char* protection_text) {
  const auto protection = keys::parse_protection(protection_text);
  if (!protection) {
    std::fprintf(stderr, "--secured-echo: unknown protection '%s'\n", protection_text);
    return 2;
  }
  itf::DdsConfig config = dds();
  config.domain_id = secured_domain(*protection);
  config.identity = (keys_dir / "identities" / identity_name("echo", *protection)).string();
  itf::Entity participant(itf::create_participant(config));
  Echo<itf::PointCloud2> clouds(participant.get(), kSecuredCloudTopic, Qos::kSensor);
  Echo<itf::Image> images(participant.get(), kSecuredImageTopic, Qos::kSensor);
  pause();  // until the benchmark kills us
  return 0;
}

std::vector<pid_t> g_echoes;  // every echo process, stopped at exit

// Starts this binary with `args` as an echo that dies with us.
void spawn_echo(std::vector<std::string> args) {
  const pid_t parent = ::getpid();
  const pid_t pid = fork();
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) _exit(0);  // the benchmark is already gone
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>("bench_dds_link"));
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv("/proc/self/exe", argv.data());
    _exit(127);
  }
  if (pid > 0) g_echoes.push_back(pid);
}

void stop_echoes() {
  for (const pid_t pid : g_echoes) kill(pid, SIGTERM);
  for (const pid_t pid : g_echoes) waitpid(pid, nullptr, 0);
  g_echoes.clear();
}

// Every bench topic for both directions, any partition: the protection under test is the
// governance's; access control is matched once per endpoint and costs nothing per sample.
std::string bench_permissions(const std::string& name, const keys::Validity& validity) {
  const auto iso = [](std::int64_t unix_s) {
    const std::time_t t = static_cast<std::time_t>(unix_s);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &tm);
    return std::string(text);
  };
  const std::string all = "<topics><topic>*</topic></topics>";
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
         "omg_shared_ca_permissions.xsd\">\n<permissions><grant name=\"" +
         name + "\"><subject_name>" + keys::subject_of(name) +
         "</subject_name><validity><not_before>" + iso(validity.not_before_s) +
         "</not_before><not_after>" + iso(validity.not_after_s) +
         "</not_after></validity><allow_rule><domains><id_range><min>0</min><max>230</max>"
         "</id_range></domains><publish>" +
         all + "</publish><subscribe>" + all + "</subscribe></allow_rule><default>DENY</default>" +
         "</grant></permissions>\n</dds>\n";
}

std::filesystem::path g_keys_dir;  // made on first use, removed at exit

// The run's keys: one CA pair, and per protection a ping and an echo identity holding that
// protection's governance.
const std::filesystem::path& run_keys() {
  static const std::filesystem::path dir = [] {
    const auto d = std::filesystem::temp_directory_path() /
                   ("zeus-bench-dds-keys-" + std::to_string(::getpid()));
    std::filesystem::remove_all(d);
    g_keys_dir = d;
    keys::init(d);
    for (const auto protection :
         {keys::Protection::kNone, keys::Protection::kSign, keys::Protection::kEncrypt}) {
      for (const char* side : {"ping", "echo"}) {
        keys::IssueOptions options;
        options.role = keys::Role::kCommander;
        options.sensors = protection;
        const std::string name = identity_name(side, protection);
        const auto identity = keys::issue(d, name, options);
        std::ofstream(identity / itf::identity_files::kPermissions)
            << keys::sign_smime(bench_permissions(name, options.validity), d / "permissions_ca.pem",
                                d / "permissions_ca_key.pem");
      }
    }
    return d;
  }();
  return dir;
}

// The ping side: sample id in header.stamp.sec, send time kept here.
template <class T>
class RoundTrip {
 public:
  struct Sample {
    double send_s;  // since the run started
    double rtt_us;
    double oneway_us;  // commands only, else 0
  };

  RoundTrip(dds_entity_t p, const std::string& topic, Qos qos)
      : ping_(p, topic + "_ping", qos_for(qos, Side::kWriter).get()),
        pong_(p, topic + "_pong", qos_for(qos, Side::kReader).get(),
              itf::ReaderEvents{[this] { on_pong(); }, {}, {}}) {
    pong_.start();
  }

  const std::vector<double>& write_us() const { return write_us_; }

  bool wait_matched(std::chrono::seconds timeout) {
    const auto end = Clock::now() + timeout;
    while (Clock::now() < end) {
      if (ping_.matched_readers() > 0 && pong_.matched_writers() > 0) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }

  // Sends `count` samples at `rate_hz`; returns the samples that came back and the number lost.
  std::pair<std::vector<Sample>, int> run(T& sample, int count, double rate_hz) {
    begin();
    const auto period =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
    auto next = Clock::now();
    for (int i = 0; i < count; ++i) {
      send(sample, i);
      next += period;
      std::this_thread::sleep_until(next);
    }
    return finish();
  }

  // run() in three steps, so several round trips can take turns sample by sample.
  void begin() {
    std::lock_guard lock(mutex_);
    sent_.clear();
    rtt_us_.clear();
    write_us_.clear();
    start_ = Clock::now();
  }
  void send(T& sample, int id) {
    sample.header.stamp.sec = id;
    {
      std::lock_guard lock(mutex_);
      sent_[id] = Clock::now();
    }
    const auto before = Clock::now();
    ping_.write(sample);
    write_us_.push_back(std::chrono::duration<double, std::micro>(Clock::now() - before).count());
  }
  std::pair<std::vector<Sample>, int> finish() {
    std::unique_lock lock(mutex_);
    done_.wait_for(lock, std::chrono::seconds(1), [&] { return rtt_us_.size() >= sent_.size(); });
    return {rtt_us_, static_cast<int>(sent_.size() - rtt_us_.size())};
  }

 private:
  void on_pong() {
    pong_.take([&](const T& s, auto&) {
      // Stamped with the sample in hand (deserialised), where ddsperf stamps its pongs: after
      // dds_take (for a 2-7 MB sample the take is a multi-MB copy).
      const auto now = Clock::now();
      std::lock_guard lock(mutex_);
      const auto it = sent_.find(s.header.stamp.sec);
      if (it == sent_.end()) return;
      const std::int64_t sent_ns =
          std::chrono::duration_cast<std::chrono::nanoseconds>(it->second.time_since_epoch())
              .count();
      const std::int64_t receipt_ns = receipt_of(s);
      rtt_us_.push_back({std::chrono::duration<double>(it->second - start_).count(),
                         std::chrono::duration<double, std::micro>(now - it->second).count(),
                         receipt_ns > 0 ? static_cast<double>(receipt_ns - sent_ns) / 1e3 : 0.0});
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
  std::vector<Sample> rtt_us_;
  std::vector<double> write_us_;  // time inside dds_write (serialise + send), main thread only
  Clock::time_point start_;
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return -1;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

template <class Sample>
void write_samples(const std::string& name, const std::vector<Sample>& samples) {
  const char* dir = std::getenv("ZEUS_BENCH_SAMPLES_DIR");
  if (dir == nullptr || *dir == '\0') return;
  std::ofstream out(std::string(dir) + "/" + name + ".txt");
  for (const auto& s : samples) out << s.send_s << ' ' << s.rtt_us << ' ' << s.oneway_us << '\n';
}

template <class T>
void report(benchmark::State& state, const std::string& name, RoundTrip<T>& rt, T& sample,
            int full_count, double rate_hz) {
  // ZEUS_BENCH_COUNT_SCALE (0..1] runs a fraction of the samples: the harness interleaves short
  // rounds with ddsperf so both see the same load.
  const char* scale_text = std::getenv("ZEUS_BENCH_COUNT_SCALE");
  const double scale = scale_text != nullptr ? std::clamp(std::atof(scale_text), 0.01, 1.0) : 1.0;
  const int count = std::max(10, static_cast<int>(full_count * scale));
  // Secured, the handshake comes first (seconds on a loaded machine).
  if (!rt.wait_matched(std::chrono::seconds(30))) {
    std::string why = "echo process not matched";
    for (const auto& refusal : itf::security_refusals()) why += "; " + refusal;
    state.SkipWithError(why.c_str());
    return;
  }
  rt.run(sample, std::min(count, 5), rate_hz);  // warm-up: discovery, buffers, page faults
  for (auto _ : state) {
    auto [samples, lost] = rt.run(sample, count, rate_hz);
    std::vector<double> rtts, oneway;
    for (const auto& s : samples) {
      rtts.push_back(s.rtt_us);
      oneway.push_back(s.oneway_us);
    }
    state.SetIterationTime(percentile(rtts, 0.5) / 1e6);
    state.counters["p50_us"] = percentile(rtts, 0.5);
    state.counters["p99_us"] = percentile(rtts, 0.99);
    if (std::is_same_v<T, itf::Command>) {
      state.counters["oneway_p50_us"] = percentile(oneway, 0.5);
      state.counters["oneway_p99_us"] = percentile(oneway, 0.99);
    }
    state.counters["write_p50_us"] = percentile(rt.write_us(), 0.5);
    state.counters["lost"] = lost;
    state.counters["sent"] = count;
    write_samples(name, samples);
  }
}

struct Link {
  itf::Entity participant{itf::create_participant(dds())};
};
Link& link() {
  static Link l;
  return l;
}

itf::Command bench_command() {
  static const std::string name = "bench";
  itf::Command c{};
  itf::set_text(c.commander_name, name);
  itf::set_text(c.header.frame_id, name);
  c.steer_rad = 0.1;
  return c;
}

void BM_CommandRoundTrip(benchmark::State& state) {
  static RoundTrip<itf::Command> rt(link().participant.get(), "command", Qos::kCommand);
  itf::Command c = bench_command();
  report(state, "command", rt, c, 500, 100.0);
}

void BM_CommandBareRoundTrip(benchmark::State& state) {
  static RoundTrip<itf::Command> rt(link().participant.get(), "command_bare", Qos::kBareReliable);
  itf::Command c = bench_command();
  report(state, "command_bare", rt, c, 500, 100.0);
}

// The command QoS against plain reliable, deadline only and liveliness only, taking turns
// sample by sample (each at a quarter of 100 Hz) in one run, so a load change on the shared
// machine hits all four alike; sequential runs differ by more than the QoS does.
void BM_CommandQosInterleaved(benchmark::State& state) {
  struct Variant {
    const char* name;
    Qos qos;
  };
  static const Variant variants[] = {{"plain", Qos::kBareReliable},
                                     {"deadline", Qos::kDeadlineOnly},
                                     {"liveliness", Qos::kLivelinessOnly},
                                     {"command", Qos::kCommand}};
  static std::vector<std::unique_ptr<RoundTrip<itf::Command>>> trips;
  if (trips.empty()) {
    for (const auto& v : variants) {
      trips.push_back(std::make_unique<RoundTrip<itf::Command>>(
          link().participant.get(), "command_" + std::string(v.name) + "_ab", v.qos));
    }
  }
  for (auto& rt : trips) {
    if (!rt->wait_matched(std::chrono::seconds(10))) {
      state.SkipWithError("echo process not matched");
      return;
    }
  }
  const char* scale_text = std::getenv("ZEUS_BENCH_COUNT_SCALE");
  const double scale = scale_text != nullptr ? std::clamp(std::atof(scale_text), 0.01, 1.0) : 1.0;
  const int per_variant = std::max(10, static_cast<int>(250 * scale));
  itf::Command c = bench_command();
  const auto period = std::chrono::milliseconds(10);
  for (auto _ : state) {
    for (int round = 0; round < 2; ++round) {  // round 0 warms up: discovery, buffers
      for (auto& rt : trips) rt->begin();
      auto next = Clock::now();
      const int count = round == 0 ? 5 : per_variant;
      for (int i = 0; i < count; ++i) {
        for (std::size_t j = 0; j < trips.size(); ++j) {  // rotated: no variant keeps a slot
          trips[(i + j) % trips.size()]->send(c, i);
          next += period;
          std::this_thread::sleep_until(next);
        }
      }
      if (round == 0) {
        for (auto& rt : trips) rt->finish();
        continue;
      }
      double command_p50 = 0;
      for (std::size_t v = 0; v < trips.size(); ++v) {
        auto [samples, lost] = trips[v]->finish();
        std::vector<double> rtts;
        for (const auto& s : samples) rtts.push_back(s.rtt_us);
        const std::string name = variants[v].name;
        state.counters[name + "_p50_us"] = percentile(rtts, 0.5);
        state.counters[name + "_p99_us"] = percentile(rtts, 0.99);
        state.counters[name + "_write_p50_us"] = percentile(trips[v]->write_us(), 0.5);
        state.counters[name + "_lost"] = lost;
        if (variants[v].qos == Qos::kCommand) command_p50 = percentile(rtts, 0.5);
      }
      state.SetIterationTime(command_p50 / 1e6);
      state.counters["sent"] = per_variant * static_cast<int>(trips.size());
    }
  }
}

// An HDL-64 revolution as a PointCloud2 borrowing this struct's storage.
struct CloudSample {
  CloudSample() {
    cloud.header.frame_id = frame;
    cloud.height = 1;
    cloud.width = kCloudPoints;
    itf::borrow(cloud.fields, fields, 4);
    cloud.point_step = 16;
    cloud.row_step = 16 * kCloudPoints;
    itf::borrow(cloud.data, bytes.data(), bytes.size());
  }
  CloudSample(const CloudSample&) = delete;
  CloudSample& operator=(const CloudSample&) = delete;
  std::vector<std::uint8_t> bytes = std::vector<std::uint8_t>(kCloudPoints * 16, 0x5a);
  char fx[2] = "x", fy[2] = "y", fz[2] = "z", fi[10] = "intensity", frame[9] = "velodyne";
  itf::PointField fields[4] = {{fx, 0, 7, 1}, {fy, 4, 7, 1}, {fz, 8, 7, 1}, {fi, 12, 7, 1}};
  itf::PointCloud2 cloud{};
};

// A 1920x1200 rgb8 Image borrowing this struct's storage.
struct ImageSample {
  ImageSample() {
    image.header.frame_id = frame;
    image.width = kImageWidth;
    image.height = kImageHeight;
    image.encoding = rgb8;
    image.step = kImageWidth * 3;
    itf::borrow(image.data, pixels.data(), pixels.size());
  }
  ImageSample(const ImageSample&) = delete;
  ImageSample& operator=(const ImageSample&) = delete;
  std::vector<std::uint8_t> pixels =
      std::vector<std::uint8_t>(std::size_t{kImageWidth} * kImageHeight * 3, 0x33);
  char rgb8[5] = "rgb8", frame[7] = "camera";
  itf::Image image{};
};

constexpr int kClouds = 100, kImages = 150;
constexpr double kCloudRateHz = 10.0, kImageRateHz = 30.0;

void BM_CloudRoundTrip(benchmark::State& state) {
  static RoundTrip<itf::PointCloud2> rt(link().participant.get(), bench_topic("cloud"),
                                        Qos::kSensor);
  static CloudSample sample;
  report(state, "cloud", rt, sample.cloud, kClouds, kCloudRateHz);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * kClouds *
                          static_cast<std::int64_t>(sample.bytes.size()));
}

void BM_ImageRoundTrip(benchmark::State& state) {
  static RoundTrip<itf::Image> rt(link().participant.get(), bench_topic("image"), Qos::kSensor);
  static ImageSample sample;
  report(state, "image", rt, sample.image, kImages, kImageRateHz);
}

// One protection's ping participant and its two round trips, with their echo process started
// beside it. Members go in reverse: the round trips' endpoints before their participant.
struct SecuredLink {
  explicit SecuredLink(keys::Protection protection)
      : participant([&] {
          spawn_echo({"--secured-echo", run_keys().string(), keys::to_string(protection)});
          itf::DdsConfig config = dds();
          config.domain_id = secured_domain(protection);
          config.identity =
              (run_keys() / "identities" / identity_name("ping", protection)).string();
          return itf::create_participant(config);
        }()),
        cloud(participant.get(), kSecuredCloudTopic, Qos::kSensor),
        image(participant.get(), kSecuredImageTopic, Qos::kSensor) {}
  itf::Entity participant;
  RoundTrip<itf::PointCloud2> cloud;
  RoundTrip<itf::Image> image;
};
std::map<keys::Protection, std::unique_ptr<SecuredLink>> g_secured;  // cleared before exit
SecuredLink& secured_link(keys::Protection protection) {
  auto& link = g_secured[protection];
  if (!link) link = std::make_unique<SecuredLink>(protection);
  return *link;
}

void BM_CloudRoundTripSecured(benchmark::State& state, keys::Protection protection) {
  auto& rt = secured_link(protection).cloud;
  static CloudSample sample;
  report(state, std::string("cloud_secured_") + keys::to_string(protection), rt, sample.cloud,
         kClouds, kCloudRateHz);
}

void BM_ImageRoundTripSecured(benchmark::State& state, keys::Protection protection) {
  auto& rt = secured_link(protection).image;
  static ImageSample sample;
  report(state, std::string("image_secured_") + keys::to_string(protection), rt, sample.image,
         kImages, kImageRateHz);
}

BENCHMARK(BM_CommandRoundTrip)->Iterations(1)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CommandBareRoundTrip)->Iterations(1)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CommandQosInterleaved)->Iterations(1)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CloudRoundTrip)->Iterations(1)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ImageRoundTrip)->Iterations(1)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_CloudRoundTripSecured, none, keys::Protection::kNone)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_CloudRoundTripSecured, sign, keys::Protection::kSign)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_CloudRoundTripSecured, encrypt, keys::Protection::kEncrypt)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ImageRoundTripSecured, none, keys::Protection::kNone)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ImageRoundTripSecured, sign, keys::Protection::kSign)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ImageRoundTripSecured, encrypt, keys::Protection::kEncrypt)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--echo") == 0) return run_echo();
  if (argc == 4 && std::strcmp(argv[1], "--secured-echo") == 0) {
    return run_secured_echo(argv[2], argv[3]);
  }
  if (argc > 1 && std::strcmp(argv[1], "--print-config") == 0) {
    std::puts(itf::loopback_config_xml().c_str());
    return 0;
  }
  spawn_echo({"--echo"});
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) {
    stop_echoes();
    return 2;
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  g_secured.clear();
  stop_echoes();
  std::error_code ec;
  if (!g_keys_dir.empty()) std::filesystem::remove_all(g_keys_dir, ec);
  return 0;
}
