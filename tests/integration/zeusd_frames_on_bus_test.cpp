// Rules that must hold for every frame as it is on the bus (vbus, real processes, the
// probe's recording): a gear change is only ever requested with the brake held in the latest
// brake frame; no command id leaves sooner than the profile's stated minimum interval; one
// forged SpeedReport (speed 0 at ~7.4 m/s, valid counter) lets no steering frame out of the
// envelope at the true speed. The rules themselves are the safety core's (h1-core).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <thread>

#include "support/bench.hpp"
#include "zeus/can/open_bus.hpp"
#include "zeus/dbc/codec.hpp"
#include "zeus/dbc/integrity.hpp"
#include "zeus/safety/limits.hpp"

namespace zeus::itest {
namespace {

using namespace std::chrono_literals;

double signal_of(const dbc::Message& m, const dbc::CanFrame& frame, const std::string& name) {
  const auto index = m.signal_index(name);
  EXPECT_TRUE(index.has_value()) << m.name << "." << name;
  if (!index) return std::nan("");
  return dbc::raw_to_physical(m.signals[*index], dbc::extract_raw(m, *index, frame.payload()));
}

bool is(const dbc::Message* m, const dbc::CanFrame& frame) {
  return m != nullptr && frame.id == m->id && frame.extended == m->extended && !frame.error;
}

// Gear frames leave every 50 ms, brake frames every 20 ms: the rule (a change only with the
// brake held) must hold for each gear frame against the brake frame the ECU saw last, not only
// for the control step that changed the request (checking only that step let P -> D out with
// 1.24-1.39 m/s^2 on the bus).
// The client shifts Drive <-> Neutral at standstill with brake pulses that just reach the hold
// threshold before letting go, the gear request staying up.
TEST(ZeusdFramesOnBus, EveryGearChangeFrameHasTheBrakeHeld) {
  ZEUS_SKIP_UNLESS_BUILT(Bench::missing_binaries());
  Bench bench("gear_frames");
  const auto commander = bench.start_commander("gear", {"--pattern", "shift_pulses"});
  ASSERT_TRUE(bench.wait_for_mode(safety::Mode::kEngaged, 15s)) << bench.zeusd().log();
  std::this_thread::sleep_for(12s);
  const dbc::Message* gear_cmd = bench.probe().message("DBW_GearCmd");
  const dbc::Message* brake_cmd = bench.probe().message("DBW_BrakeCmd");
  const dbc::Message* gear_report = bench.probe().message("DBW_GearReport");
  ASSERT_TRUE(gear_cmd && brake_cmd && gear_report);
  const double hold = bench.profile().limits.brake_hold_decel_mps2;
  double brake = 0.0;
  double reported = 0.0;  // none until the first report
  int changes = 0;
  int shifts = 0;
  for (const auto& frame : bench.probe().frames()) {
    if (is(brake_cmd, frame)) brake = signal_of(*brake_cmd, frame, "BrakeDecelCmd");
    if (is(gear_report, frame)) {
      const double gear = signal_of(*gear_report, frame, "Gear");
      if (reported != 0.0 && gear != reported) ++shifts;
      reported = gear;
    }
    if (!is(gear_cmd, frame)) continue;
    const double requested = signal_of(*gear_cmd, frame, "GearRequest");
    if (requested == 0.0 || requested == reported) continue;  // none, or no change
    ++changes;
    EXPECT_GE(brake, hold - 1e-6) << "gear " << requested << " requested (reported " << reported
                                  << ") with the brake at " << brake << " m/s^2 in the latest "
                                  << "brake frame";
  }
  std::printf("%d gear frames requested a change, the car shifted %d times\n", changes, shifts);
  EXPECT_GE(shifts, 2) << "the client's shifts never happened: the test saw nothing";
}

// Inter-frame intervals of every command id against the profile's stated minimum. A client at
// 70 Hz beats against zeusd's 12.5 ms fallback tick (the command arrives just after it); one
// at 1 kHz has a command waiting at every step.
void expect_command_rate_within_the_profile(const std::string& name, const std::string& rate_hz) {
  Bench bench(name);
  const auto commander = bench.start_commander(name, {"--rate-hz", rate_hz});
  ASSERT_TRUE(bench.wait_for_mode(safety::Mode::kEngaged, 15s)) << bench.zeusd().log();
  const std::int64_t from_ns = last_sent(bench.command_log(name))->wall_ns;
  std::this_thread::sleep_for(3s);
  // Bus stamps are when zeusd wrote each frame (CLOCK_REALTIME), zeusd keeps the gap on
  // CLOCK_MONOTONIC from its previous sends: only the two clocks' drift over a few ms (NTP
  // slews at most 500 ppm) separates them.
  constexpr std::int64_t kJitterNs = 50'000;
  std::map<std::uint32_t, std::int64_t> last_ns;
  std::map<std::uint32_t, std::int64_t> closest_ns;
  const auto whitelist = bench.profile().tx_whitelist();
  for (const auto& frame : bench.probe().frames()) {
    if (frame.stamp_ns < from_ns) continue;
    const auto message = std::find_if(whitelist.begin(), whitelist.end(), [&](const auto& m) {
      return m.id == frame.id && m.extended == frame.extended && !frame.error;
    });
    if (message == whitelist.end()) continue;
    if (const auto last = last_ns.find(frame.id); last != last_ns.end()) {
      const std::int64_t gap = frame.stamp_ns - last->second;
      auto& closest = closest_ns.try_emplace(frame.id, gap).first->second;
      closest = std::min(closest, gap);
    }
    last_ns[frame.id] = frame.stamp_ns;
  }
  ASSERT_FALSE(closest_ns.empty()) << "no command frames recorded";
  for (const auto& message : whitelist) {
    const auto* m = bench.profile().car.dbc->find_message(message.id, message.extended);
    const std::string what = m ? m->name : std::to_string(message.id);
    ASSERT_TRUE(closest_ns.contains(message.id)) << what << " never sent";
    const std::int64_t closest = closest_ns[message.id];
    std::printf("%s at %s Hz: closest frames %.2f ms apart (stated minimum %.2f ms)\n",
                what.c_str(), rate_hz.c_str(), static_cast<double>(closest) / 1e6,
                static_cast<double>(message.min_interval_ns) / 1e6);
    EXPECT_GT(message.min_interval_ns, 0)
        << what << ": the profile states no minimum transmit interval";
    EXPECT_GE(closest, message.min_interval_ns - kJitterNs)
        << what << " frames " << static_cast<double>(closest) / 1e6 << " ms apart";
  }
}

TEST(ZeusdFramesOnBus, CommandFramesNeverCloserThanStatedAt70Hz) {
  ZEUS_SKIP_UNLESS_BUILT(Bench::missing_binaries());
  expect_command_rate_within_the_profile("rate70", "70");
}

TEST(ZeusdFramesOnBus, CommandFramesNeverCloserThanStatedAt1kHz) {
  ZEUS_SKIP_UNLESS_BUILT(Bench::missing_binaries());
  expect_command_rate_within_the_profile("rate1k", "1000");
}

// The steering envelope at speed v: the largest |angle| inside the lateral-acceleration bound.
double angle_bound(const safety::Limits& limits, double v) {
  const double curvature = limits.lat_accel_max_mps2 / std::max(v * v, 1e-6);
  return std::min(limits.steer_angle_max_rad, safety::steer_from_curvature(limits, curvature));
}

// One SpeedReport saying 0 at 7.4 m/s (valid counter) opens the low-speed steering envelope for
// a frame unless the speed is cross-checked: 0.6 rad/s against 0.34 allowed, 3.13 m/s^2 lateral. A
// forged report is not one of zeusd's own ids, so the speed cross-check must catch it; every
// steering frame is judged here at the true speed (the simulator's own SpeedReports).
TEST(ZeusdFramesOnBus, ForgedSpeedReportLetsNoSteeringFrameOutOfTheEnvelope) {
  ZEUS_SKIP_UNLESS_BUILT(Bench::missing_binaries());
  Bench bench("forged_speed");
  const auto commander = bench.start_commander(
      "fast", {"--cruise", "7.6", "--accel", "1.5", "--steer-amplitude", "0.5"});
  ASSERT_TRUE(bench.wait_for_mode(safety::Mode::kEngaged, 15s)) << bench.zeusd().log();
  ASSERT_TRUE(
      bench.wait_for_sim([](const auto& s) { return s.value("speed_mps", 0.0) > 7.2; }, 20s))
      << bench.control().state().dump();
  const auto& limits = bench.profile().limits;
  const dbc::Message* steer = bench.probe().message("DBW_SteeringCmd");
  const dbc::Message* speed = bench.probe().message("DBW_SpeedReport");
  ASSERT_TRUE(steer && speed);

  // Inject while the steering sits at its lateral bound with the client asking for more: at a
  // believed speed of 0 the core would let it move on at the low-speed rate. Right after one of
  // the ECU's SpeedReports, so zeusd steps on the forged one before the ECU's next (which then
  // repeats its counter: rx_counter, the step after).
  auto injector = can::open_bus(bench.bus_uri());
  // The forged frame must follow an ECU SpeedReport within its 10 ms cycle: this thread polls
  // the bus at the bench's client priority, so load on the machine cannot make it miss that.
  const RealtimeThreadScope realtime;
  std::optional<dbc::CanFrame> forged;
  double steer_angle = 0.0;
  const auto until = std::chrono::steady_clock::now() + 10s;
  std::size_t seen = bench.probe().size();
  while (!forged && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(200us);
    const auto fresh = bench.probe().frames_since(seen);
    seen += fresh.size();
    for (const auto& f : fresh) {
      if (is(steer, f)) steer_angle = signal_of(*steer, f, "SteerAngleCmd");
    }
    const auto speed_frame =
        std::find_if(fresh.rbegin(), fresh.rend(), [&](const auto& f) { return is(speed, f); });
    const auto sent = last_sent(bench.command_log("fast"));
    if (speed_frame == fresh.rend() || !sent) continue;
    const double v = signal_of(*speed, *speed_frame, "VehicleSpeed");
    if (std::abs(steer_angle) < 0.9 * angle_bound(limits, v) ||
        std::abs(sent->steer_rad) < std::abs(steer_angle) + 0.05 ||
        sent->steer_rad * steer_angle < 0.0) {
      continue;
    }
    dbc::EncodeOptions options;
    options.counter = dbc::next_counter(*speed, *dbc::counter_value(*speed, *speed_frame));
    auto frame = dbc::encode_frame(
        *speed, std::vector<dbc::SignalAssignment>{{"VehicleSpeed", 0.0}}, options);
    ASSERT_TRUE(frame.ok());
    ASSERT_EQ(injector->send(frame.value()), can::SendResult::kSent);
    forged = frame.value();
    std::printf("forged SpeedReport 0 m/s (counter %llu) at %.2f m/s, steering at %.4f rad\n",
                static_cast<unsigned long long>(options.counter), v, steer_angle);
  }
  ASSERT_TRUE(forged.has_value()) << "the steering never sat at its bound";
  std::this_thread::sleep_for(300ms);

  double true_speed = 0.0;
  bool have_previous = false;  // the previous active steering frame
  std::int64_t previous_ns = 0;
  double previous_angle = 0.0;
  int judged = 0;
  for (const auto& frame : bench.probe().frames()) {
    if (is(speed, frame)) {
      if (frame == *forged) continue;  // the lie, not the car's speed
      true_speed = signal_of(*speed, frame, "VehicleSpeed");
    }
    if (!is(steer, frame) || true_speed < 6.5) continue;
    if (signal_of(*steer, frame, "SteerCmdActive") < 0.5) {
      have_previous = false;
      continue;
    }
    const double angle = signal_of(*steer, frame, "SteerAngleCmd");
    if (have_previous) {
      ++judged;
      const double dt_s = static_cast<double>(frame.stamp_ns - previous_ns) / 1e9;
      const double step = std::abs(angle - previous_angle);
      const double allowed = safety::max_steer_rate_radps(limits, true_speed) * (dt_s + 0.002);
      EXPECT_LE(step, allowed + 2e-4)
          << "steering moved " << step << " rad in " << dt_s * 1e3 << " ms at " << true_speed
          << " m/s (" << step / dt_s << " rad/s)";
      const double lateral =
          true_speed * true_speed * std::abs(safety::curvature_from_steer(limits, angle));
      if (std::abs(angle) > std::abs(previous_angle) + 1e-4) {  // moving further out
        EXPECT_LE(lateral, limits.lat_accel_max_mps2 * 1.01)
            << "lateral acceleration " << lateral << " m/s^2 at " << true_speed << " m/s";
      }
    }
    have_previous = true;
    previous_ns = frame.stamp_ns;
    previous_angle = angle;
  }
  EXPECT_GT(judged, 100);
}

}  // namespace
}  // namespace zeus::itest
