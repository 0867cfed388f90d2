// zeus-gnss-sim: a simulated GNSS receiver. Emits NMEA or NovAtel OEM7 (binary or ASCII) for a
// trajectory at a fixed rate over a TCP server or a pty, so the real driver runs unchanged.
// SIGUSR1 pauses/resumes output (watchdog tests), SIGUSR2 turns it into noise and back (a
// receiver gone wrong); SIGINT/SIGTERM stop cleanly.
#include <signal.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <random>

#include "zeus/gnss_sim/emitter.hpp"
#include "zeus/gnss_sim/trajectory.hpp"
#include "zeus/hal/clock.hpp"
#include "zeus/io/byte_stream.hpp"

namespace {

std::atomic<bool> g_stop{false};
std::atomic<bool> g_paused{false};
std::atomic<bool> g_garbage{false};

void on_stop(int) {
  g_stop = true;
}
void on_pause_toggle(int) {
  g_paused = !g_paused.load();
}
void on_garbage_toggle(int) {
  g_garbage = !g_garbage.load();
}

void sleep_until(std::int64_t deadline_ns) {
  const timespec ts{static_cast<time_t>(deadline_ns / 1'000'000'000),
                    static_cast<long>(deadline_ns % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR && !g_stop) {
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"zeus-gnss-sim: simulated GNSS receiver (NMEA / NovAtel OEM7) over TCP or a pty"};
  std::string output = "tcp-listen:127.0.0.1:5017";
  std::string protocol = "nmea";
  std::string trajectory = "circle";
  double rate_hz = 10.0;
  double duration_s = 0.0;
  double pause_after_s = -1.0;
  double pause_for_s = 0.0;
  double radius_m = 20.0;
  double speed_mps = 5.0;
  std::vector<double> origin{43.6629, -79.3957, 76.0};
  std::string talker = "GN";
  app.add_option("-o,--output", output, "tcp-listen:HOST:PORT (port 0 = any) or pty:[LINK]")
      ->capture_default_str();
  app.add_option("-p,--protocol", protocol, "nmea | oem7-binary | oem7-ascii")
      ->capture_default_str();
  app.add_option("-t,--trajectory", trajectory, "static | circle | file:PATH (CSV t_s,lat,lon,alt)")
      ->capture_default_str();
  app.add_option("-r,--rate-hz", rate_hz, "epochs per second")
      ->check(CLI::Range(0.1, 100.0))
      ->capture_default_str();
  app.add_option("--origin", origin, "lat_deg lon_deg alt_hae_m")
      ->expected(3)
      ->capture_default_str();
  app.add_option("--radius-m", radius_m, "circle radius")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--speed-mps", speed_mps, "circle speed")->capture_default_str();
  app.add_option("--talker", talker, "NMEA talker id (GP, GN, GL, GA, GB, BD, GQ)")
      ->capture_default_str();
  app.add_option("--duration-s", duration_s, "stop after this long (0 = run until signalled)");
  app.add_option("--pause-after-s", pause_after_s, "go silent after this long (watchdog tests)");
  app.add_option("--pause-for-s", pause_for_s, "...for this long (0 = for good)");
  CLI11_PARSE(app, argc, argv);
  spdlog::set_default_logger(spdlog::stderr_color_mt("gnss-sim"));

  std::unique_ptr<zeus::gnss_sim::Trajectory> path;
  std::unique_ptr<zeus::io::ByteStream> stream;
  zeus::gnss_sim::EmitterOptions options;
  try {
    const zeus::gnss_sim::Origin o{origin[0], origin[1], origin[2]};
    if (trajectory == "static") {
      path = zeus::gnss_sim::make_static(o);
    } else if (trajectory == "circle") {
      path = zeus::gnss_sim::make_circle(o, radius_m, speed_mps);
    } else if (trajectory.starts_with("file:")) {
      path = zeus::gnss_sim::make_from_file(trajectory.substr(5));
    } else {
      throw std::invalid_argument("trajectory '" + trajectory +
                                  "' is not static, circle or file:PATH");
    }
    options.protocol = zeus::gnss_sim::parse_protocol(protocol);
    options.talker = talker;
    if (talker.size() != 2)
      throw std::invalid_argument("talker '" + talker + "' is not two letters");
    if (!output.starts_with("tcp-listen:") && !output.starts_with("pty:")) {
      throw std::invalid_argument("output '" + output +
                                  "' must be tcp-listen:HOST:PORT or pty:[LINK]");
    }
    stream = zeus::io::open_stream(output);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  zeus::gnss_sim::Emitter emitter(options);

  struct sigaction stop_action {};
  stop_action.sa_handler = on_stop;
  sigaction(SIGINT, &stop_action, nullptr);
  sigaction(SIGTERM, &stop_action, nullptr);
  struct sigaction pause_action {};
  pause_action.sa_handler = on_pause_toggle;
  sigaction(SIGUSR1, &pause_action, nullptr);
  struct sigaction garbage_action {};
  garbage_action.sa_handler = on_garbage_toggle;
  sigaction(SIGUSR2, &garbage_action, nullptr);
  signal(SIGPIPE, SIG_IGN);

  // The endpoint line lets a test or script find a kernel-chosen port or the pty path.
  std::printf("endpoint %s\n", stream->endpoint().c_str());
  std::fflush(stdout);
  spdlog::info("{} {} at {} Hz on {}", protocol, trajectory, rate_hz, stream->endpoint());

  const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / rate_hz));
  const std::int64_t start = zeus::hal::monotonic_ns();
  // Epochs on whole multiples of the period in UTC, as receivers do.
  const std::int64_t utc_start = zeus::hal::realtime_ns() / period_ns * period_ns;
  std::uint64_t epochs = 0;
  std::vector<std::uint8_t> sink(4096);
  std::mt19937 garbage(0x6a75636b);  // fixed seed: a failing run can be repeated
  for (std::int64_t k = 0; !g_stop; ++k) {
    const std::int64_t due = start + k * period_ns;
    sleep_until(due);
    if (g_stop) break;
    const double t_s = static_cast<double>(k * period_ns) * 1e-9;
    if (duration_s > 0 && t_s >= duration_s) break;
    while (stream->read(sink).bytes > 0) {  // accept clients, discard what they send
    }
    const bool scheduled_pause = pause_after_s >= 0 && t_s >= pause_after_s &&
                                 (pause_for_s <= 0 || t_s < pause_after_s + pause_for_s);
    if (g_paused || scheduled_pause) continue;
    auto bytes = emitter.epoch(path->at(t_s), utc_start + k * period_ns);
    if (g_garbage) {
      for (auto& b : bytes) b = static_cast<std::uint8_t>(garbage());
    }
    stream->write(bytes);
    ++epochs;
  }
  spdlog::info("stopped after {} epochs", epochs);
  return 0;
}
