// zeus-itest-commander: the commanding client of the integration tests, a separate process so
// tests can SIGKILL or SIGSTOP it. It connects with zeus_client, arms, engages and drives a
// steering/accel profile, writing one line per command sent ("sent seq=N wall_ns=T steer_rad=S
// accel_mps2=A") with an unbuffered write, so the last line survives a SIGKILL.
#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <thread>

#include "zeus/client/client.hpp"
#include "zeus/hal/clock.hpp"
#include "zeus/interface/messages.hpp"
#include "zeus/interface/text.hpp"
#include "zeus/interface/time.hpp"

namespace {

void log_line(int fd, const std::string& line) {
  const std::string text = line + "\n";
  if (::write(fd, text.data(), text.size()) < 0) std::perror("write");
}

const char* mode_name(const zeus::client::Reply& reply) {
  return reply.mode ? zeus::safety::to_string(*reply.mode) : "none";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"integration-test commander: arm, engage, drive a profile"};
  std::string name = "itest-commander";
  std::string log_path;
  std::string pattern = "sine";
  double rate_hz = 50.0;
  double duration_s = 0.0;
  double accel_mps2 = 0.5;
  double cruise_mps = 2.0;
  double steer_amplitude_rad = 0.1;
  bool engage = true;
  double curvature_1pm = std::nan("");
  app.add_option("--name", name, "commander name");
  std::string identity;
  app.add_option("--identity", identity, "DDS Security identity directory");
  app.add_option("--log", log_path, "command log (one line per command)")->required();
  app.add_option("--pattern", pattern,
                 "sine: steer sine + accelerate to cruise; hold: constant; shift_pulses: at "
                 "standstill, shift Drive <-> Neutral with brake pulses just long enough")
      ->check(CLI::IsMember({"sine", "hold", "shift_pulses"}));
  app.add_option("--rate-hz", rate_hz, "command rate");
  app.add_option("--duration-s", duration_s, "stop after this long (0 = until killed)");
  app.add_option("--accel", accel_mps2, "accel while below --cruise");
  app.add_option("--cruise", cruise_mps, "target speed [m/s]");
  app.add_option("--steer-amplitude", steer_amplitude_rad, "sine amplitude [rad]");
  app.add_option("--engage", engage, "arm and engage (false: only send commands)");
  bool arm_only = false;
  app.add_flag("--arm-only", arm_only, "arm but do not engage (stays ARMED)");
  std::string poison;
  app.add_option("--poison", poison,
                 "once engaged, every 0.5 s one bad command between the good ones: nan (NaN "
                 "steering), huge (1e9 rad and 1e9 m/s^2) or future (stamped 10 s ahead)")
      ->check(CLI::IsMember({"nan", "huge", "future"}));
  double slow_after_s = 0.0;
  double slow_rate_hz = 0.0;
  app.add_option("--slow-after-s", slow_after_s,
                 "this long after engaging, command at --slow-rate-hz instead (a client that "
                 "falls behind)");
  app.add_option("--slow-rate-hz", slow_rate_hz, "the rate after --slow-after-s")
      ->check(CLI::PositiveNumber);
  app.add_option("--curvature", curvature_1pm, "steer by this path curvature [1/m] once in Drive");
  CLI11_PARSE(app, argc, argv);
  if ((slow_after_s > 0.0) != (slow_rate_hz > 0.0)) {
    std::fprintf(stderr, "--slow-after-s and --slow-rate-hz go together\n");
    return 2;
  }

  const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND, 0644);
  if (fd < 0) {
    std::perror(log_path.c_str());
    return 2;
  }
  zeus::client::ClientConfig config;
  config.name = name;
  config.dds.identity = identity;
  zeus::client::Client car(config);
  if (!car.wait_for_daemon(std::chrono::seconds(10))) {
    log_line(fd, "error daemon not found");
    return 1;
  }
  log_line(fd, "connected id=" + car.id());
  // What the client library tells its user when zeusd stops taking its commands.
  car.on_lease_lost(
      [fd](const std::string& why) { log_line(fd, "lease_lost why=\"" + why + "\""); });

  const auto period_of = [](double hz) {
    return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(1.0 / hz));
  };
  auto period = period_of(rate_hz);
  std::optional<std::chrono::steady_clock::time_point> engaged_at;
  const auto start = std::chrono::steady_clock::now();
  auto next = start;
  bool engaged = !engage;
  // shift_pulses: the gear asked for, and the brake pulse (full brake, then released for
  // 0.35 s) that grows by 10 ms per try until the shift happens, then starts 30 ms shorter.
  zeus::client::Gear shift_target = zeus::client::Gear::kDrive;
  double pulse_s = 0.12;
  double pulse_start_s = 0.0;
  bool armed = false;
  int attempts = 0;
  double poisoned_at_s = 0.0;
  while (duration_s <= 0.0 ||
         std::chrono::steady_clock::now() - start < std::chrono::duration<double>(duration_s)) {
    const double t =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto state = car.vehicle_state();
    const double speed = state ? state->speed_mps : 0.0;
    zeus::client::Command command;
    // A car whose gear is not by wire (gm_global_a) is put in Drive by hand (the simulator's
    // --initial-gear): asking it for a gear would be refused.
    const auto status = car.status();
    const bool shifts = status && status->capabilities.gear_by_wire;
    if (shifts) command.gear = zeus::client::Gear::kDrive;
    const bool in_drive = state && state->gear == zeus::client::Gear::kDrive;
    if (pattern == "shift_pulses") {
      // A client braking just long enough for a shift and letting go at once: the brake
      // reaches the hold threshold only at the end of a pulse, the gear request staying up
      // (the case where a gear frame can leave with the brake below the threshold).
      if (state && state->gear == shift_target) {
        shift_target = shift_target == zeus::client::Gear::kDrive ? zeus::client::Gear::kNeutral
                                                                  : zeus::client::Gear::kDrive;
        pulse_s = std::max(0.05, pulse_s - 0.04);  // the next try (this pulse ends as it was)
        if (t - pulse_start_s < pulse_s) pulse_start_s = t - pulse_s;
      } else if (t - pulse_start_s > pulse_s + 0.35) {
        pulse_s += 0.01;
        pulse_start_s = t;
      }
      if (shifts) command.gear = shift_target;
      command.brake_fraction = t - pulse_start_s < pulse_s ? 1.0 : 0.0;
      command.accel_mps2 = 0.0;
    } else if (!in_drive) {
      // Shifting out of Park needs standstill with the brake held: hold it, ask for Drive.
      command.brake_fraction = 0.6;
      command.accel_mps2 = 0.0;
    } else if (pattern == "sine") {
      command.steer_rad = steer_amplitude_rad * std::sin(2.0 * M_PI * 0.25 * t);
      command.accel_mps2 = speed < cruise_mps ? accel_mps2 : 0.0;
    } else {
      command.accel_mps2 = accel_mps2;
    }
    if (in_drive && std::isfinite(curvature_1pm)) command.curvature_1pm = curvature_1pm;
    if (!poison.empty() && engaged && in_drive && t - poisoned_at_s >= 0.5) {
      poisoned_at_s = t;
      const std::uint64_t sequence = car.next_sequence();
      log_line(fd, fmt::format("poisoned kind={} seq={}", poison, sequence));
      if (poison == "future") {
        // Not numbered by the client: the good command after it reuses the sequence, which
        // zeusd has not accepted (a rejected command leaves the sequence history alone).
        zeus::interface::Command w {};
        w.header.stamp = zeus::interface::to_time(zeus::hal::realtime_ns() + 10'000'000'000);
        zeus::interface::set_text(w.header.frame_id, car.id());
        zeus::interface::set_text(w.commander_name, name);
        w.sequence_number = sequence;
        w.steer_mode = zeus_msgs_msg_Command_Constants_STEER_ANGLE;
        w.steer_rad = 0.3;
        w.longitudinal_mode = zeus_msgs_msg_Command_Constants_LONGITUDINAL_ACCEL;
        w.gear = zeus::interface::kGearUnchanged;
        car.send_wire(w);
      } else {
        zeus::client::Command bad = command;
        bad.steer_rad = poison == "nan" ? std::nan("") : 1e9;
        if (poison == "huge") bad.accel_mps2 = 1e9;
        car.send(bad);
      }
    }
    // Logged before sending, stamped no later than the command itself: a SIGKILL between the
    // send and the log line must not hide a command the daemon did receive.
    const std::uint64_t sequence = car.next_sequence();
    log_line(fd, fmt::format("sent seq={} wall_ns={} steer_rad={:.5f} accel_mps2={:.4f}", sequence,
                             zeus::hal::realtime_ns(), command.steer_rad, command.accel_mps2));
    if (!car.send(command)) log_line(fd, fmt::format("send_failed seq={}", sequence));
    // Engaging needs a fresh command first, so arm/engage after the first commands.
    if (!engaged && t > 0.1 && attempts < 50) {
      ++attempts;
      if (!armed) {
        const auto reply = car.arm();
        log_line(fd, fmt::format("arm accepted={} reason=\"{}\" state={}", reply.accepted,
                                 reply.reason, mode_name(reply)));
        armed = reply.accepted;
      }
      if (armed && arm_only) {
        engaged = true;  // done: ARMED is where this client stays
      } else if (armed) {
        const auto reply = car.engage();
        log_line(fd, fmt::format("engage accepted={} reason=\"{}\" state={}", reply.accepted,
                                 reply.reason, mode_name(reply)));
        engaged = reply.accepted;
        armed = engaged || reply.mode == zeus::client::Mode::kArmed;
        if (engaged) engaged_at = std::chrono::steady_clock::now();
      }
      next = std::chrono::steady_clock::now();
    }
    if (slow_rate_hz > 0.0 && engaged_at && period != period_of(slow_rate_hz) &&
        std::chrono::steady_clock::now() - *engaged_at >=
            std::chrono::duration<double>(slow_after_s)) {
      period = period_of(slow_rate_hz);
      log_line(fd, fmt::format("slowed rate_hz={} after seq={}", slow_rate_hz, sequence));
    }
    next += period;
    std::this_thread::sleep_until(next);
  }
  car.disengage();
  log_line(fd, "done");
  return 0;
}
