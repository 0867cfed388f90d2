// zeus-sim: one world behind every simulated device. The world moves the ego car (the by-wire
// ECU and vehicle model of zeus-vehicle-sim, on a CAN bus), and the LIDAR, camera and GNSS
// report that world at the car's true pose on their real wire formats and ports, so zeusd's
// drivers run unchanged. Command line and clocks: docs/sim.md ("zeus-sim command line and
// scenario file").
#include <fmt/format.h>
#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <thread>

#include "ground_truth.hpp"
#include "zeus/can/open_bus.hpp"
#include "zeus/hal/clock.hpp"
#include "zeus/hal/config_error.hpp"
#include "zeus/io/byte_stream.hpp"
#include "zeus/io/udp_socket.hpp"
#include "zeus/lidar/calibration.hpp"
#include "zeus/sim_camera/mjpeg_server.hpp"
#include "zeus/sim_vehicle/control_server.hpp"
#include "zeus/sim_world/sensor_suite.hpp"
#include "zeus/sim_world/session.hpp"
#include "zeus/vehicle/profile.hpp"

namespace {

using namespace zeus;
using nlohmann::json;

std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop = true;
}

// 2026-01-01T00:00:00Z: the UTC of t = 0 in lockstep, so stamps do not depend on the host.
constexpr std::int64_t kLockstepUtcNs = 1'767'225'600'000'000'000;

// The calling thread at SCHED_FIFO `priority` (real time only): what zeusd judges by its timing,
// the car's CAN reports and the LIDAR's sweeps, keeps its pace beside other work on the machine.
void realtime_thread(int priority, const char* what) {
  if (priority == 0) return;
  sched_param param{};
  param.sched_priority = priority;
  if (const int e = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &param); e != 0)
    throw hal::ConfigError(
        fmt::format("--realtime-priority {}: the {} thread cannot have "
                    "SCHED_FIFO ({}; needs CAP_SYS_NICE or RLIMIT_RTPRIO)",
                    priority, what, std::strerror(e)));
}

bool is_loopback(const io::UdpEndpoint& endpoint) {
  return (ntohl(endpoint.address.sin_addr.s_addr) >> 24) == 127;
}

struct Options {
  std::string scenario, bus, profile = "zeus_dbw", dbc, rig, gnss = "tcp-listen:127.0.0.1:5017";
  std::string gnss_protocol = "nmea", lidar_data = "127.0.0.1:2368",
              lidar_position = "127.0.0.1:8308", camera_port = "8090", control, clock = "realtime";
  std::string judge_json, state_out, revolution_log, log_level = "info";
  double state_rate_hz = 50;
  int realtime_priority =
      0;  // SCHED_FIFO: the car's thread (the LIDAR's 10 below), the steps'; 0 = off
  double gnss_rate_hz = 10, step_ms = 10, duration_s = 0, ecu_timeout_ms = 200;
  std::optional<std::uint64_t> seed;
  bool ground_truth = false;
};

// Each LIDAR data packet in which the azimuth passes 0 (where zeusd's driver cuts revolutions by
// default, so the packet that completes one): its UTC stamp (that of its first firing, on the
// wire's clock) and the CLOCK_MONOTONIC time it had been sent, one line each. The end-to-end
// latency harness starts its clock there.
class RevolutionLog {
 public:
  explicit RevolutionLog(const std::string& path) : out_(path, std::ios::trunc) {
    if (!out_) throw std::runtime_error("cannot write --revolution-log " + path);
    out_ << "# utc_ns mono_ns: a LIDAR data packet crossing azimuth 0, sent\n" << std::flush;
  }
  void sent(std::span<const std::uint8_t> packet, std::int64_t utc_ns) {
    const std::int64_t sent_ns = hal::monotonic_ns();
    bool crossed = false;
    // Twelve 100-byte blocks, each a flag and then its azimuth (0.01 degree, little endian).
    for (std::size_t at = 2; at + 2 <= packet.size() && at < 1200; at += 100) {
      const int azimuth = packet[at] | (packet[at + 1] << 8);
      crossed |= last_azimuth_ >= 0 && azimuth < last_azimuth_;
      last_azimuth_ = azimuth;
    }
    if (crossed) out_ << utc_ns << ' ' << sent_ns << '\n' << std::flush;
  }

 private:
  std::ofstream out_;
  int last_azimuth_ = -1;
};

// The devices' outputs: where each stream's bytes go.
struct Outputs {
  std::unique_ptr<io::ByteStream> gnss;
  std::optional<io::UdpSocket> udp;
  std::optional<io::UdpEndpoint> lidar_data, lidar_position;
  std::unique_ptr<sim_camera::MjpegServer> camera;
  std::unique_ptr<RevolutionLog> revolutions;
};

class Runner {
 public:
  Runner(const Options& options, sim_world::Session& session, const sim_world::SensorRig& rig,
         can::CanBus& bus, Outputs& outputs, std::int64_t utc_base_ns)
      : options_(options),
        session_(session),
        bus_(bus),
        out_(outputs),
        lidar_(rig.lidar, utc_base_ns),
        camera_(rig.camera),
        gnss_(session.map(), rig, session.scenario().noise.gnss,
              options.seed.value_or(session.scenario().seed), gnss_options(options), utc_base_ns) {}

  static sim_world::GnssStreamOptions gnss_options(const Options& o) {
    sim_world::GnssStreamOptions g;
    g.emitter.protocol = gnss_sim::parse_protocol(o.gnss_protocol);
    g.rate_hz = o.gnss_rate_hz;
    return g;
  }

  // The car and the bus up to t_ns: frames received act now, reports due are sent. Without
  // `frames_waiting` (the caller's poll saw the bus idle) the bus is not read.
  void vehicle_until(std::int64_t t_ns, bool frames_waiting = true) {
    if (frames_waiting)
      while (auto frame = bus_.receive(std::chrono::nanoseconds(0))) session_.on_frame(*frame);
    frames_.clear();
    session_.advance(t_ns, frames_);
    for (const auto& frame : frames_) {
      const auto r = bus_.send(frame);
      if (r != can::SendResult::kSent && r != can::SendResult::kQueued && send_failures_++ == 0)
        spdlog::warn("CAN send failed ({}): {}", can::to_string(r), bus_.last_error());
    }
  }

  void lidar_until(std::int64_t t_ns) {
    if (!out_.lidar_data) return;
    const bool stopped = session_.faults_at(t_ns).lidar_stopped;
    lidar_.run_until(
        session_, t_ns, stopped,
        [&](std::span<const std::uint8_t> b) {
          out_.udp->send_to(b, *out_.lidar_data);
          if (out_.revolutions) out_.revolutions->sent(b, lidar_.last_packet_utc_ns());
        },
        out_.lidar_position ? sim_world::ByteSink([&](std::span<const std::uint8_t> b) {
          out_.udp->send_to(b, *out_.lidar_position);
        })
                            : sim_world::ByteSink());
  }

  void camera_until(std::int64_t t_ns) {
    if (!out_.camera) return;
    out_.camera->accept_viewers(0);
    camera_.run_until(session_, t_ns, session_.faults_at(t_ns).camera_stopped,
                      [&](std::span<const std::uint8_t> jpeg) { out_.camera->send_frame(jpeg); });
  }

  // Real time: waits, taking the viewers that connect meanwhile, until the next frame is due
  // (at most max_wait_ms), then renders what is due. A camera thread then wakes once a frame.
  void camera_wait_and_render(const std::function<std::int64_t()>& now_ns, int max_wait_ms) {
    if (!out_.camera) return;
    const std::int64_t wait_ns = camera_.next_due_ns() - now_ns();
    if (wait_ns > 0)
      out_.camera->accept_viewers(
          static_cast<int>(std::min<std::int64_t>(max_wait_ms, (wait_ns + 999'999) / 1'000'000)));
    camera_until(now_ns());
  }

  // Accepts GNSS clients and discards what they send.
  void gnss_input() {
    if (!out_.gnss) return;
    while (out_.gnss->read(gnss_scratch_).bytes > 0) {
    }
  }

  // The GNSS epochs due up to t_ns, to every client.
  void gnss_output(std::int64_t t_ns) {
    if (!out_.gnss) return;
    gnss_.run_until(session_, t_ns, [&](std::span<const std::uint8_t> b) { out_.gnss->write(b); });
  }

  void gnss_until(std::int64_t t_ns) {
    gnss_input();
    gnss_output(t_ns);
  }

  // Everything up to t_ns (lockstep): the car and the GNSS, then the LIDAR on this thread and
  // the camera on another side by side, as they run in real time. The wall time each part took
  // is the stepper's measure of how much faster than real time the world can be simulated.
  void all_until(std::int64_t t_ns) {
    const auto timed = [](std::int64_t& total, auto&& part) {
      const std::int64_t start = hal::monotonic_ns();
      part();
      total += hal::monotonic_ns() - start;
    };
    timed(work_.vehicle_ns, [&] { vehicle_until(t_ns); });
    timed(work_.gnss_ns, [&] { gnss_until(t_ns); });
    timed(work_.sensors_ns, [&] {
      if (!out_.camera) return timed(work_.lidar_ns, [&] { lidar_until(t_ns); });
      std::exception_ptr camera_error;
      std::thread camera([&] {
        try {
          timed(work_.camera_ns, [&] { camera_until(t_ns); });
        } catch (...) {
          camera_error = std::current_exception();
        }
      });
      timed(work_.lidar_ns, [&] { lidar_until(t_ns); });
      camera.join();
      if (camera_error) std::rethrow_exception(camera_error);
    });
  }

  // The lockstep work so far, in a step's reply.
  json work_json() const {
    const auto s = [](std::int64_t ns) { return static_cast<double>(ns) * 1e-9; };
    return {{"sim_s", s(session_.now_ns())},
            {"total_s", s(work_.vehicle_ns + work_.gnss_ns + work_.sensors_ns)},
            {"vehicle_s", s(work_.vehicle_ns)},
            {"gnss_s", s(work_.gnss_ns)},
            {"lidar_s", s(work_.lidar_ns)},
            {"camera_s", s(work_.camera_ns)},
            {"lidar_rays", lidar_.rays_cast()},
            {"lidar_packets", lidar_.packets()},
            {"camera_frames", camera_.frames()}};
  }

  std::string handle_line(const std::string& line, bool lockstep, bool& quit) {
    json request;
    try {
      request = json::parse(line);
    } catch (const json::parse_error& e) {
      return json{{"ok", false}, {"error", std::string("not JSON: ") + e.what()}}.dump();
    }
    const std::string cmd = request.is_object() ? request.value("cmd", "") : "";
    if (cmd == "quit") {
      quit = true;
      return json{{"ok", true}}.dump();
    }
    if (cmd == "judge") {
      return json{{"ok", true}, {"judge", json::parse(sim_world::to_json(session_.judge_result()))}}
          .dump();
    }
    if (cmd == "step") {
      if (!lockstep) return json{{"ok", false}, {"error", "'step' needs --clock lockstep"}}.dump();
      const double dt_ms = request.value("dt_ms", options_.step_ms);
      if (!(dt_ms > 0.0 && dt_ms <= 60'000.0))
        return json{{"ok", false}, {"error", "'dt_ms' must be in (0, 60000]"}}.dump();
      const std::int64_t end = session_.now_ns() + static_cast<std::int64_t>(dt_ms * 1e6);
      const auto step_ns = static_cast<std::int64_t>(options_.step_ms * 1e6);
      while (session_.now_ns() < end) all_until(std::min(end, session_.now_ns() + step_ns));
      return json{{"ok", true}, {"state", session_.state_json()}, {"work", work_json()}}.dump();
    }
    if (cmd == "state") return json{{"ok", true}, {"state", session_.state_json()}}.dump();
    return session_.handle(request).dump();
  }

  std::uint64_t lidar_packets() const { return lidar_.packets(); }
  std::uint64_t camera_frames() const { return camera_.frames(); }
  std::uint64_t gnss_epochs() const { return gnss_.epochs(); }

 private:
  const Options& options_;
  sim_world::Session& session_;
  can::CanBus& bus_;
  Outputs& out_;
  sim_world::LidarStream lidar_;
  sim_world::CameraStream camera_;
  sim_world::GnssStream gnss_;
  std::vector<dbc::CanFrame> frames_;
  std::vector<std::uint8_t> gnss_scratch_ = std::vector<std::uint8_t>(4096);
  std::uint64_t send_failures_ = 0;
  struct {
    std::int64_t vehicle_ns = 0, gnss_ns = 0, lidar_ns = 0, camera_ns = 0;
    std::int64_t sensors_ns = 0;  // the LIDAR and the camera side by side: the longer of the two
  } work_;
};

int run(const Options& options) {
  // Inputs first: every problem with them is reported before anything is opened.
  const sim_world::Scenario scenario = sim_world::load_scenario(options.scenario);
  sim_world::Map map = sim_world::scenario_map(scenario);
  sim_world::SensorRig rig = !options.rig.empty() ? sim_world::load_rig(options.rig)
                             : scenario.rig_path  ? sim_world::load_rig(*scenario.rig_path)
                                                  : sim_world::default_rig();
  const std::uint64_t seed = options.seed.value_or(scenario.seed);
  rig.lidar.seed = seed;
  rig.lidar.noise = {scenario.noise.lidar_range_sigma_m, scenario.noise.lidar_dropout};
  rig.camera.rig.seed = seed;
  rig.camera.rig.noise_sigma = scenario.noise.camera_sigma;

  std::filesystem::path profile_path = options.profile;
  if (options.profile.find('/') == std::string::npos && profile_path.extension() != ".yaml")
    profile_path = vehicle::shipped_profile(options.profile);
  vehicle::LoadOptions load_options;
  if (!options.dbc.empty()) load_options.dbc_override = options.dbc;
  auto loaded = vehicle::load_profile(profile_path, load_options);
  if (!loaded) throw hal::ConfigError(loaded.error_message());
  const vehicle::Profile profile = std::move(loaded).value();

  sim_vehicle::SimOptions sim_options;
  sim_options.ecu.command_timeout_ns = static_cast<std::int64_t>(options.ecu_timeout_ms * 1e6);
  sim_options.ecu.override_steer_torque_nm = profile.ecu.override_steer_torque_nm;
  sim_world::Session session(scenario, map, profile, sim_options);

  const bool lockstep = options.clock == "lockstep";
  auto bus = can::open_bus(options.bus);
  Outputs outputs;
  if (!options.revolution_log.empty())
    outputs.revolutions = std::make_unique<RevolutionLog>(options.revolution_log);
  if (options.gnss != "none") {
    if (!options.gnss.starts_with("tcp-listen:") && !options.gnss.starts_with("pty:"))
      throw hal::ConfigError("--gnss '" + options.gnss +
                             "' must be tcp-listen:HOST:PORT, pty:[LINK] or none");
    outputs.gnss = io::open_stream(options.gnss);
  }
  if (options.lidar_data != "none") {
    outputs.lidar_data = io::UdpEndpoint::parse(options.lidar_data);
    if (options.lidar_position != "none")
      outputs.lidar_position = io::UdpEndpoint::parse(options.lidar_position);
    if (!is_loopback(*outputs.lidar_data) ||
        (outputs.lidar_position && !is_loopback(*outputs.lidar_position)))
      throw hal::ConfigError("the LIDAR only sends to 127.0.0.0/8 (bench safety)");
    outputs.udp = io::UdpSocket::bind("127.0.0.1:0");
  }
  if (options.camera_port != "none") {
    int port = 0;
    try {
      port = std::stoi(options.camera_port);
    } catch (const std::exception&) {
      port = -1;
    }
    if (port < 0 || port > 65535)
      throw hal::ConfigError("--camera-port '" + options.camera_port +
                             "' is not a port (0-65535) or none");
    outputs.camera = std::make_unique<sim_camera::MjpegServer>(static_cast<std::uint16_t>(port));
  }
  std::unique_ptr<sim_vehicle::ControlServer> control;
  if (!options.control.empty())
    control = std::make_unique<sim_vehicle::ControlServer>(options.control);
  std::unique_ptr<sim_world::GroundTruthPublisher> truth;
  if (options.ground_truth) truth = std::make_unique<sim_world::GroundTruthPublisher>(map);

  const std::int64_t utc_base = lockstep ? kLockstepUtcNs : hal::realtime_ns();
  Runner runner(options, session, rig, *bus, outputs, utc_base);

  // The endpoint lines let a supervisor use kernel-chosen ports.
  if (outputs.gnss) std::printf("endpoint gnss %s\n", outputs.gnss->endpoint().c_str());
  if (outputs.lidar_data)
    std::printf("endpoint lidar %s %s\n", outputs.lidar_data->to_string().c_str(),
                outputs.lidar_position ? outputs.lidar_position->to_string().c_str() : "none");
  if (outputs.camera) std::printf("endpoint camera %s\n", outputs.camera->url().c_str());
  if (control) std::printf("endpoint control %s\n", options.control.c_str());
  std::printf("ready\n");
  std::fflush(stdout);
  spdlog::info(
      "zeus-sim: scenario {}, map {}, profile {}, bus {}, {} clock, LIDAR {}, camera "
      "{}x{} at {} Hz",
      scenario.file.string(), scenario.map_path.string(), profile.name, bus->uri(), options.clock,
      lidar::to_string(rig.lidar.model), rig.camera.rig.intrinsics.width,
      rig.camera.rig.intrinsics.height, rig.camera.rate_hz);

  const auto duration_ns = static_cast<std::int64_t>(options.duration_s * 1e9);
  const auto wall_start = std::chrono::steady_clock::now();
  bool quit = false;
  auto serve_control = [&] {
    if (!control) return;
    control->serve(
        [&](const std::string& line) { return runner.handle_line(line, lockstep, quit); });
  };
  auto publish_truth = [&] {
    if (truth) truth->publish(session.truth());
  };
  // zeus-vehicle-sim's --state-out: the car's ground truth as JSON lines (with the sim time).
  std::ofstream state_file;
  if (!options.state_out.empty()) {
    state_file.open(options.state_out, std::ios::app);
    if (!state_file) throw hal::ConfigError("cannot open --state-out " + options.state_out);
  }
  const auto state_period_ns = static_cast<std::int64_t>(1e9 / options.state_rate_hz);
  std::int64_t next_state_ns = 0;
  auto write_state = [&] {
    if (!state_file.is_open() || session.now_ns() < next_state_ns) return;
    state_file << session.state_json().dump() << '\n';
    state_file.flush();
    next_state_ns = session.now_ns() + state_period_ns;
  };

  if (lockstep) {
    // The steps' thread (and the camera's helper it starts each step): a stepper pacing the
    // world at the wall clock's pace needs each step done in its share.
    realtime_thread(options.realtime_priority, "stepping");
    const auto step_ns = static_cast<std::int64_t>(options.step_ms * 1e6);
    std::int64_t next_truth_ns = 0;
    while (!g_stop && !quit && (duration_ns == 0 || session.now_ns() < duration_ns)) {
      if (control) {
        std::vector<pollfd> fds{{control->fd(), POLLIN, 0}};
        for (const auto& c : control->clients()) fds.push_back({c.fd, POLLIN, 0});
        ::poll(fds.data(), fds.size(), 20);
        serve_control();
      } else {
        runner.all_until(session.now_ns() + step_ns);
      }
      if (truth && session.now_ns() >= next_truth_ns) {
        publish_truth();
        next_truth_ns = session.now_ns() + 100'000'000;
      }
      write_state();
    }
  } else {
    // Real time: the car and the bus on this thread at 1 kHz; the LIDAR and the camera render
    // on their own threads so a slow frame never delays a CAN report.
    const std::int64_t start = hal::monotonic_ns();
    auto elapsed = [&] { return hal::monotonic_ns() - start; };
    std::atomic<bool> done{false};
    std::exception_ptr thread_error;
    // The LIDAR renders at SCHED_FIFO 10 below the car (at least 1): above compilers and other
    // normal work, which otherwise delay a sweep past zeusd's LIDAR watchdog (191 ms seen), but
    // below a client under `chrt -f 10`: casting a sweep is bulk work, and at the car's priority
    // it starved such a client's 50 Hz commands into zeusd's command timeout (51 sends over
    // 30 ms apart in 94 s of a soak; none in the same soak with the LIDAR below the client).
    const int lidar_priority =
        options.realtime_priority > 0 ? std::max(1, options.realtime_priority - 10) : 0;
    std::thread lidar_thread([&] {
      // Named for top -H and /proc (the car's thread keeps the process's name).
      ::pthread_setname_np(::pthread_self(), "sim-lidar");
      try {
        realtime_thread(lidar_priority, "LIDAR");
      } catch (...) {
        thread_error = std::current_exception();
        done = true;
      }
      while (!done) {
        runner.lidar_until(elapsed());
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    });
    std::thread camera_thread([&] {
      if (!outputs.camera) return;
      ::pthread_setname_np(::pthread_self(), "sim-camera");
      // Below the car and the LIDAR: a frame is the longest piece of work here and the least
      // urgent one (zeusd warns on a late frame but safe-stops on a late LIDAR sweep), so on a
      // loaded machine the frames slow down first. Raising a nice value is always permitted.
      const auto self = static_cast<id_t>(::gettid());
      ::setpriority(PRIO_PROCESS, self, std::min(19, ::getpriority(PRIO_PROCESS, self) + 10));
      // Asleep in poll(2) between frames (a viewer connecting wakes it); 50 ms at most, so the
      // end of the run is seen.
      while (!done) runner.camera_wait_and_render(elapsed, 50);
    });
    std::int64_t next_tick = 0, next_truth_ns = 0;
    try {
      realtime_thread(options.realtime_priority, "car's");  // after the camera's was made
    } catch (...) {
      thread_error = std::current_exception();
      done = true;
    }
    // The car's thread sleeps in one ppoll(2) until its next 1 ms tick or until one of its
    // sockets has something, and reads only the sockets that do: a tick with nothing to read
    // costs that one call (reading every socket at every tick made it ~6 calls, 1000 times a
    // second). The fds are the bus, then the GNSS stream, then the control socket and its
    // clients.
    std::vector<pollfd> fds;
    const std::size_t gnss_fd = 1, control_fds = outputs.gnss ? 2 : 1;
    while (!done && !g_stop && !quit && (duration_ns == 0 || elapsed() < duration_ns)) {
      fds.clear();
      fds.push_back({bus->fd(), POLLIN, 0});
      if (outputs.gnss) fds.push_back({outputs.gnss->fd(), POLLIN, 0});
      if (control) {
        fds.push_back({control->fd(), POLLIN, 0});
        for (const auto& c : control->clients()) fds.push_back({c.fd, POLLIN, 0});
      }
      const std::int64_t wait_ns = std::max<std::int64_t>(0, next_tick - elapsed());
      const timespec timeout{static_cast<time_t>(wait_ns / 1'000'000'000),
                             static_cast<long>(wait_ns % 1'000'000'000)};
      if (::ppoll(fds.data(), fds.size(), &timeout, nullptr) < 0)
        for (auto& fd : fds) fd.revents = 0;  // EINTR: a signal, the loop condition says more
      if (std::any_of(fds.begin() + static_cast<std::ptrdiff_t>(control_fds), fds.end(),
                      [](const pollfd& fd) { return fd.revents != 0; }))
        serve_control();
      const std::int64_t now = elapsed();
      // A frame waiting is taken at once (as an ECU does): left for the next tick, it kept the
      // bus readable and this loop spinning at SCHED_FIFO until then.
      const bool frames_waiting = fds[0].revents != 0;
      if (now >= next_tick || frames_waiting) runner.vehicle_until(now, frames_waiting);
      if (outputs.gnss && fds[gnss_fd].revents != 0) runner.gnss_input();
      if (now >= next_tick) {
        runner.gnss_output(now);
        next_tick += 1'000'000;
        if (next_tick <= now) next_tick = now + 1'000'000;
      }
      if (truth && now >= next_truth_ns) {
        publish_truth();
        next_truth_ns = now + 100'000'000;
      }
      write_state();
    }
    done = true;
    lidar_thread.join();
    camera_thread.join();
    if (thread_error) std::rethrow_exception(thread_error);
  }

  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const double sim_s = static_cast<double>(session.now_ns()) * 1e-9;
  const sim_world::JudgeResult result = session.judge_result();
  std::fprintf(stderr, "%s", sim_world::summary_table(result).c_str());
  std::fprintf(stderr,
               "zeus-sim: %.2f s simulated in %.2f s (real-time factor %.2f); %llu LIDAR "
               "packets, %llu camera frames, %llu GNSS epochs\n",
               sim_s, wall_s, wall_s > 0 ? sim_s / wall_s : 0.0,
               static_cast<unsigned long long>(runner.lidar_packets()),
               static_cast<unsigned long long>(runner.camera_frames()),
               static_cast<unsigned long long>(runner.gnss_epochs()));
  if (!options.judge_json.empty()) {
    std::ofstream out(options.judge_json, std::ios::trunc);
    out << sim_world::to_json(result);
    if (!out) throw hal::ConfigError("cannot write --judge-json " + options.judge_json);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"zeus-sim: one simulated world behind the car, its LIDAR, camera and GNSS"};
  Options o;
  cli.add_option("--scenario", o.scenario, "scenario YAML (docs/sim.md)")->required();
  cli.add_option("--bus", o.bus, "CAN bus URI (vbus:NAME, socketcan:IFACE)")->required();
  cli.add_option("--profile", o.profile, "shipped profile name or a profile YAML path")
      ->capture_default_str();
  cli.add_option("--dbc", o.dbc, "DBC file to use instead of the profile's");
  cli.add_option("--rig", o.rig, "sensor rig YAML (default: the scenario's, else built in)");
  cli.add_option("--gnss", o.gnss, "tcp-listen:HOST:PORT (port 0 = any), pty:[LINK] or none")
      ->capture_default_str();
  cli.add_option("--gnss-protocol", o.gnss_protocol, "nmea | oem7-binary | oem7-ascii")
      ->check(CLI::IsMember({"nmea", "oem7-binary", "oem7-ascii"}))
      ->capture_default_str();
  cli.add_option("--gnss-rate-hz", o.gnss_rate_hz, "GNSS epochs per second")
      ->check(CLI::Range(0.1, 100.0))
      ->capture_default_str();
  cli.add_option("--lidar-data", o.lidar_data, "HOST:PORT on 127.0.0.0/8, or none")
      ->capture_default_str();
  cli.add_option("--lidar-position", o.lidar_position, "HOST:PORT on 127.0.0.0/8, or none")
      ->capture_default_str();
  cli.add_option("--camera-port", o.camera_port, "MJPEG over HTTP on 127.0.0.1 (0 = any), or none")
      ->capture_default_str();
  cli.add_option("--control", o.control, "UNIX socket for JSON-line control requests");
  cli.add_option("--clock", o.clock, "realtime or lockstep")
      ->check(CLI::IsMember({"realtime", "lockstep"}))
      ->capture_default_str();
  cli.add_option("--step-ms", o.step_ms, "lockstep step")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  cli.add_option("--seed", o.seed, "noise seed (default: the scenario's)");
  cli.add_option("--duration", o.duration_s, "simulated seconds to run (0 = until signalled)")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--ecu-timeout-ms", o.ecu_timeout_ms,
                 "the ECU drops enable after this long without a valid command")
      ->check(CLI::Range(10.0, 10000.0))
      ->capture_default_str();
  cli.add_option("--judge-json", o.judge_json, "write the judge's result here at the end");
  cli.add_option("--revolution-log", o.revolution_log,
                 "log each LIDAR packet that completes a revolution (azimuth 0): its UTC stamp "
                 "and CLOCK_MONOTONIC send time, ns");
  cli.add_option("--state-out", o.state_out,
                 "append the car's ground-truth state as JSON lines here (as zeus-vehicle-sim)");
  cli.add_option("--state-rate-hz", o.state_rate_hz, "state lines per simulated second")
      ->check(CLI::Range(0.1, 1000.0))
      ->capture_default_str();
  cli.add_option(
         "--realtime-priority", o.realtime_priority,
         "SCHED_FIFO priority of the car's thread in real time (the LIDAR's is 10 below, "
         "at least 1; the camera renders at normal scheduling) or of the steps' (lockstep); "
         "0 = off")
      ->check(CLI::Range(0, 99))
      ->capture_default_str();
  cli.add_flag("--ground-truth", o.ground_truth,
               "publish ground truth over DDS (evaluation only; domain ZEUS_DDS_DOMAIN)");
  cli.add_option("--log-level", o.log_level, "trace, debug, info, warn, error")
      ->capture_default_str();
  CLI11_PARSE(cli, argc, argv);
  spdlog::set_default_logger(spdlog::stderr_color_mt("zeus-sim"));
  spdlog::set_level(spdlog::level::from_str(o.log_level));

  struct sigaction stop {};
  stop.sa_handler = on_signal;
  sigaction(SIGINT, &stop, nullptr);
  sigaction(SIGTERM, &stop, nullptr);
  sigaction(SIGHUP, &stop, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
  try {
    return run(o);
  } catch (const hal::ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}
