// zeus-vehicle-sim: the by-wire ECU and the car on a CAN bus, with a JSON-line control channel
// for fault injection and ground truth. See docs/vehicle.md.
#include <fcntl.h>
#include <poll.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "zeus/can/open_bus.hpp"
#include "zeus/hal/clock.hpp"
#include "zeus/hal/config_error.hpp"
#include "zeus/sim_vehicle/simulator.hpp"
#include "zeus/vehicle/profile.hpp"

namespace {

using nlohmann::json;
using zeus::sim_vehicle::Simulator;

std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop = true;
}

struct Client {
  int fd = -1;
  std::string buffer;
};

// A listening UNIX stream socket; each client sends JSON lines and gets one line per request.
class ControlServer {
 public:
  explicit ControlServer(const std::string& path) : path_(path) {
    if (path.size() >= sizeof(sockaddr_un::sun_path)) {
      throw zeus::hal::ConfigError("--control path too long (max 107 bytes): " + path);
    }
    fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw zeus::hal::ConfigError("socket(AF_UNIX): " + std::string(strerror(errno)));
    ::unlink(path.c_str());
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::strncpy(addr.sun_path, path.c_str(), sizeof(addr.sun_path) - 1);
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0 ||
        ::listen(fd_, 8) != 0) {
      const std::string why = strerror(errno);
      ::close(fd_);
      throw zeus::hal::ConfigError("cannot listen on " + path + ": " + why);
    }
  }
  ~ControlServer() {
    for (auto& c : clients_) ::close(c.fd);
    if (fd_ >= 0) ::close(fd_);
    ::unlink(path_.c_str());
  }
  ControlServer(const ControlServer&) = delete;
  ControlServer& operator=(const ControlServer&) = delete;

  int fd() const { return fd_; }
  std::vector<Client>& clients() { return clients_; }

  void accept_clients() {
    for (;;) {
      const int c = ::accept4(fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (c < 0) return;
      clients_.push_back({c, {}});
    }
  }

 private:
  std::string path_;
  int fd_ = -1;
  std::vector<Client> clients_;
};

void write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const auto n = ::write(fd, text.data() + done, text.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && (errno == EAGAIN || errno == EINTR)) {
      pollfd p{fd, POLLOUT, 0};
      ::poll(&p, 1, 100);
    } else {
      return;  // client went away: nothing to tell it
    }
  }
}

struct App {
  Simulator& sim;
  zeus::can::CanBus& bus;
  bool lockstep = false;
  bool quit = false;
  std::vector<zeus::dbc::CanFrame> out;
  std::uint64_t send_failures = 0;

  void drain_bus(std::int64_t now_ns) {
    while (auto frame = bus.receive(std::chrono::nanoseconds(0))) sim.on_frame(*frame, now_ns);
  }

  void advance(std::int64_t now_ns) {
    out.clear();
    sim.advance(now_ns, out);
    for (const auto& frame : out) {
      const auto r = bus.send(frame);
      if (r != zeus::can::SendResult::kSent && r != zeus::can::SendResult::kQueued) {
        if (send_failures++ == 0) {
          spdlog::warn("send failed ({}): {}", zeus::can::to_string(r), bus.last_error());
        }
      }
    }
  }

  // Lockstep: time moves only when asked, 1 ms at a time, reading the bus in between.
  void step(std::int64_t dt_ns) {
    const std::int64_t end = sim.now_ns() + dt_ns;
    while (sim.now_ns() < end) {
      drain_bus(sim.now_ns());
      advance(std::min(end, sim.now_ns() + 1'000'000));
    }
  }

  std::string handle_line(const std::string& line, std::int64_t now_ns) {
    json request;
    try {
      request = json::parse(line);
    } catch (const json::parse_error& e) {
      return json{{"ok", false}, {"error", std::string("not JSON: ") + e.what()}}.dump();
    }
    if (request.is_object() && request.value("cmd", "") == "quit") {
      quit = true;
      return json{{"ok", true}}.dump();
    }
    if (request.is_object() && request.value("cmd", "") == "step") {
      if (!lockstep) return json{{"ok", false}, {"error", "'step' needs --lockstep"}}.dump();
      const auto dt_ms = request.value("dt_ms", 10.0);
      if (!(dt_ms > 0.0 && dt_ms <= 60'000.0)) {
        return json{{"ok", false}, {"error", "'dt_ms' must be in (0, 60000]"}}.dump();
      }
      step(static_cast<std::int64_t>(dt_ms * 1e6));
      return json{{"ok", true}, {"state", sim.state_json()}}.dump();
    }
    return sim.handle(request, now_ns).dump();
  }

  // Splits buffered input into lines; answers each on reply_fd.
  void consume(std::string& buffer, int reply_fd, std::int64_t now_ns) {
    std::size_t pos;
    while ((pos = buffer.find('\n')) != std::string::npos) {
      const auto line = buffer.substr(0, pos);
      buffer.erase(0, pos + 1);
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      write_all(reply_fd, handle_line(line, lockstep ? sim.now_ns() : now_ns) + "\n");
    }
    if (buffer.size() > 65536) buffer.clear();  // a line that long is garbage
  }
};

// Reads what is available; false on EOF/error.
bool read_some(int fd, std::string& buffer) {
  char chunk[4096];
  for (;;) {
    const auto n = ::read(fd, chunk, sizeof(chunk));
    if (n > 0) {
      buffer.append(chunk, static_cast<std::size_t>(n));
      continue;
    }
    if (n == 0) return false;
    return errno == EAGAIN || errno == EINTR;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"zeus-vehicle-sim: emulates the by-wire ECU and the car on a CAN bus"};
  std::string bus_uri;
  std::string profile_arg = "zeus_dbw";
  std::string dbc_path;
  std::string control_path;
  bool stdin_control = false;
  std::string state_out;
  double state_rate_hz = 50.0;
  bool lockstep = false;
  double ecu_timeout_ms = 200.0;
  std::string initial_gear = "park";
  double duration_s = 0.0;
  std::string log_level = "info";
  cli.add_option("--bus", bus_uri, "CAN bus URI (vbus:NAME, socketcan:IFACE)")->required();
  cli.add_option("--profile", profile_arg,
                 "shipped profile name (zeus_dbw, gm_global_a) or a profile YAML path")
      ->capture_default_str();
  cli.add_option("--dbc", dbc_path, "DBC file to use instead of the profile's");
  cli.add_option("--control", control_path, "UNIX socket for JSON-line control requests");
  cli.add_flag("--stdin-control", stdin_control, "also read JSON-line requests on stdin");
  cli.add_option("--state-out", state_out, "append the ground-truth state as JSON lines here");
  cli.add_option("--state-rate-hz", state_rate_hz, "state lines per second")
      ->check(CLI::Range(0.1, 1000.0))
      ->capture_default_str();
  cli.add_flag("--lockstep", lockstep,
               "time advances only on {\"cmd\":\"step\",\"dt_ms\":N} control requests");
  cli.add_option("--ecu-timeout-ms", ecu_timeout_ms,
                 "the ECU drops enable after this long without a valid command")
      ->check(CLI::Range(10.0, 10000.0))
      ->capture_default_str();
  cli.add_option("--initial-gear", initial_gear, "park, reverse, neutral or drive")
      ->check([](const std::string& text) -> std::string {
        const auto gear = zeus::vehicle::parse_gear(text);
        if (gear && *gear != zeus::vehicle::Gear::kNone) return {};
        return "expected park, reverse, neutral or drive, got '" + text + "'";
      })
      ->capture_default_str();
  cli.add_option("--duration-s", duration_s, "exit after this long (0 = run until signalled)");
  cli.add_option("--log-level", log_level, "trace, debug, info, warn, error")
      ->capture_default_str();
  CLI11_PARSE(cli, argc, argv);
  spdlog::set_level(spdlog::level::from_str(log_level));

  std::filesystem::path profile_path = profile_arg;
  if (profile_arg.find('/') == std::string::npos && profile_path.extension() != ".yaml") {
    profile_path = zeus::vehicle::shipped_profile(profile_arg);
  }
  zeus::vehicle::LoadOptions load_options;
  if (!dbc_path.empty()) load_options.dbc_override = dbc_path;
  auto loaded = zeus::vehicle::load_profile(profile_path, load_options);
  if (!loaded) {
    spdlog::error("{}", loaded.error_message());
    return 2;
  }
  const auto profile = std::move(loaded).value();

  std::unique_ptr<zeus::can::CanBus> bus;
  try {
    bus = zeus::can::open_bus(bus_uri);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }

  zeus::sim_vehicle::SimOptions options;
  options.ecu.command_timeout_ns = static_cast<std::int64_t>(ecu_timeout_ms * 1e6);
  options.ecu.override_steer_torque_nm = profile.ecu.override_steer_torque_nm;
  options.initial_gear = *zeus::vehicle::parse_gear(initial_gear);  // checked by the option
  const std::int64_t start_ns = zeus::hal::monotonic_ns();
  Simulator sim(profile, options, start_ns);
  App app{sim, *bus, lockstep, false, {}, 0};

  std::unique_ptr<ControlServer> control;
  try {
    if (!control_path.empty()) control = std::make_unique<ControlServer>(control_path);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  std::ofstream state_file;
  if (!state_out.empty()) {
    state_file.open(state_out, std::ios::app);
    if (!state_file) {
      spdlog::error("cannot open --state-out {}: {}", state_out, strerror(errno));
      return 2;
    }
  }
  std::string stdin_buffer;
  if (stdin_control) ::fcntl(0, F_SETFL, ::fcntl(0, F_GETFL) | O_NONBLOCK);

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGPIPE, SIG_IGN);
  spdlog::info("zeus-vehicle-sim: profile {} ({}), bus {}, {} reports, {}", profile.name,
               profile.dbc_path.string(), bus->uri(), profile.reports.size(),
               lockstep ? "lockstep" : "real time");

  const auto state_period_ns = static_cast<std::int64_t>(1e9 / state_rate_hz);
  std::int64_t next_state_ns = start_ns;
  std::int64_t next_tick_ns = start_ns;
  const std::int64_t stop_ns =
      duration_s > 0.0 ? start_ns + static_cast<std::int64_t>(duration_s * 1e9) : 0;

  while (!g_stop && !app.quit) {
    std::vector<pollfd> fds;
    fds.push_back({bus->fd(), POLLIN, 0});
    if (control) {
      fds.push_back({control->fd(), POLLIN, 0});
      for (const auto& c : control->clients()) fds.push_back({c.fd, POLLIN, 0});
    }
    if (stdin_control) fds.push_back({0, POLLIN, 0});
    // Sleep until the next 1 ms tick to the nanosecond: a millisecond poll() timeout truncates
    // the sub-millisecond wait to 0 and spins between ticks (~40% of a core on an idle bus).
    const std::int64_t wait_ns =
        lockstep ? 20'000'000 : std::max<std::int64_t>(0, next_tick_ns - zeus::hal::monotonic_ns());
    const timespec timeout{static_cast<time_t>(wait_ns / 1'000'000'000),
                           static_cast<long>(wait_ns % 1'000'000'000)};
    ::ppoll(fds.data(), fds.size(), &timeout, nullptr);
    const std::int64_t now = zeus::hal::monotonic_ns();

    if (!lockstep) app.drain_bus(now);
    if (control) {
      control->accept_clients();
      auto& clients = control->clients();
      for (std::size_t i = 0; i < clients.size();) {
        const bool alive = read_some(clients[i].fd, clients[i].buffer);
        app.consume(clients[i].buffer, clients[i].fd, now);
        if (!alive) {
          ::close(clients[i].fd);
          clients.erase(clients.begin() + static_cast<std::ptrdiff_t>(i));
        } else {
          ++i;
        }
      }
    }
    if (stdin_control) {
      if (!read_some(0, stdin_buffer)) stdin_control = false;
      app.consume(stdin_buffer, 1, now);
    }
    if (!lockstep && now >= next_tick_ns) {
      app.advance(now);
      next_tick_ns += 1'000'000;
      if (next_tick_ns <= now) next_tick_ns = now + 1'000'000;
    }
    const std::int64_t sim_now = lockstep ? sim.now_ns() : now;
    if (state_file.is_open() && sim_now >= next_state_ns) {
      state_file << sim.state_json().dump() << '\n';
      state_file.flush();
      next_state_ns = sim_now + state_period_ns;
    }
    if (stop_ns != 0 && now >= stop_ns) break;
  }
  if (state_file.is_open()) state_file << sim.state_json().dump() << '\n';
  spdlog::info("zeus-vehicle-sim: stopping; {} frames sent, ECU {}", sim.frames_sent(),
               zeus::sim_vehicle::to_string(sim.ecu().status().state));
  return 0;
}
