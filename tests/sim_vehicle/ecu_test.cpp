// The simulated by-wire ECU and the simulator core, fed by the daemon's real encoder: enable
// logic, its own command timeout, counter/checksum checks, driver override, fault injection.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "zeus/can/error_frame.hpp"
#include "zeus/dbc/codec.hpp"
#include "zeus/sim_vehicle/dbw_ecu.hpp"
#include "zeus/sim_vehicle/simulator.hpp"
#include "zeus/testing/frame_collector.hpp"
#include "zeus/vehicle_adapter/decoder.hpp"
#include "zeus/vehicle_adapter/encoder.hpp"
#include "zeus/vehicle_adapter/profile.hpp"

namespace zeus::sim_vehicle {
namespace {

constexpr std::int64_t kPeriod = 10'000'000;

// As zeusd loads it: the simulator is given its car's side (`.car`), the encoder all of it.
vehicle_adapter::SafetyProfile load_zeus_dbw() {
  auto p = vehicle_adapter::load_profile(std::string(ZEUS_SOURCE_DIR) +
                                         "/daemon/profiles/zeus_dbw.yaml");
  if (!p) throw std::runtime_error(p.error_message());
  return std::move(p).value();
}

using Collect = ::zeus::testing::FrameCollector;

class EcuTest : public ::testing::Test {
 protected:
  EcuTest()
      : profile(load_zeus_dbw()),
        encoder(std::move(vehicle_adapter::ProfileEncoder::create(profile, kPeriod)).value()),
        ecu(profile.car, EcuParams{}) {}

  // One 10 ms control cycle from the "daemon" into the ECU.
  void cycle(const safety::Actuation& a, const DriverInput& driver = {}) {
    Collect sink;
    encoder.encode(a, {now, tick++}, sink);
    for (const auto& f : sink.frames) ecu.on_frame(f, now);
    now += kPeriod;
    ecu.update(now, driver);
  }

  static safety::Actuation engaged(double steer = 0.1, double accel = 0.5) {
    safety::Actuation a;
    a.enable = true;
    a.steer_angle_rad = steer;
    a.accel_mps2 = accel;
    return a;
  }

  vehicle_adapter::SafetyProfile profile;
  vehicle_adapter::ProfileEncoder encoder;
  DbwEcu ecu;
  std::int64_t now = 1'000'000'000;
  std::uint64_t tick = 0;
};

TEST_F(EcuTest, EnablesOnRequestAndForwardsTheCommands) {
  cycle({});
  EXPECT_FALSE(ecu.status().enabled);
  EXPECT_FALSE(ecu.request().steer_active);
  cycle(engaged());
  cycle(engaged());
  ASSERT_TRUE(ecu.status().enabled);
  const auto r = ecu.request();
  EXPECT_TRUE(r.steer_active);
  EXPECT_NEAR(r.steer_angle_rad, 0.1, 1e-4);
  EXPECT_TRUE(r.long_active);
  EXPECT_NEAR(r.accel_mps2, 0.5, 1e-3);
  EXPECT_EQ(ecu.status().state, EcuState::kEnabled);
}

TEST_F(EcuTest, DropsEnableWhenCommandsStop) {
  for (int i = 0; i < 5; ++i) cycle(engaged());
  ASSERT_TRUE(ecu.status().enabled);
  ecu.update(now + 150'000'000, {});
  EXPECT_TRUE(ecu.status().enabled);  // inside the 200 ms ECU timeout
  ecu.update(now + 250'000'000, {});
  EXPECT_FALSE(ecu.status().enabled);
  EXPECT_EQ(ecu.status().state, EcuState::kFault);
  EXPECT_EQ(ecu.status().timeouts, 1U);
  EXPECT_FALSE(ecu.request().long_active);
}

TEST_F(EcuTest, DriverOverrideDisengagesAndNeedsARelease) {
  for (int i = 0; i < 5; ++i) cycle(engaged());
  DriverInput driver;
  driver.steer_torque_nm = 4.0;
  cycle(engaged(), driver);
  EXPECT_FALSE(ecu.status().enabled);
  EXPECT_TRUE(ecu.status().override_steer);
  cycle(engaged());  // driver let go, but the daemon still asks: no re-engage by itself
  EXPECT_FALSE(ecu.status().enabled);
  cycle({});
  cycle({});  // release seen (EnableRequest=0)
  cycle(engaged());
  cycle(engaged());
  EXPECT_TRUE(ecu.status().enabled);
}

TEST_F(EcuTest, BadChecksumWhileEnabledFaultsAndIsIgnored) {
  for (int i = 0; i < 5; ++i) cycle(engaged(0.1));
  Collect sink;
  encoder.encode(engaged(-0.3), {now, tick++}, sink);
  for (auto f : sink.frames) {
    if (f.id == 0x061) f.data[7] ^= 0xFF;
    ecu.on_frame(f, now);
  }
  ecu.update(now, {});
  EXPECT_FALSE(ecu.status().enabled);
  EXPECT_EQ(ecu.status().commands_bad_checksum, 1U);
  EXPECT_NE(ecu.reported_faults() & (1U << static_cast<unsigned>(vehicle::FaultKind::kCmdChecksum)),
            0U);
}

TEST_F(EcuTest, SkippedCounterWhileEnabledFaults) {
  for (int i = 0; i < 5; ++i) cycle(engaged());
  tick += 2;  // the daemon "skips" two cycles: counters jump
  cycle(engaged());
  EXPECT_FALSE(ecu.status().enabled);
  EXPECT_GE(ecu.status().commands_bad_counter, 1U);
  // Releasing clears the command faults; the release must itself be a valid frame: the first
  // DBW_EnableCmd after the skip is out of sequence too (the ECU resynchronises on it).
  for (int i = 0; i < 3; ++i) cycle({});
  EXPECT_EQ(ecu.reported_faults(), 0U);
}

TEST_F(EcuTest, InjectedFaultBlocksEnabling) {
  ecu.inject_faults(1U << static_cast<unsigned>(vehicle::FaultKind::kSteer));
  cycle(engaged());
  cycle(engaged());
  EXPECT_FALSE(ecu.status().enabled);
  EXPECT_EQ(ecu.status().state, EcuState::kFault);
  ecu.clear_injected_faults();
  cycle(engaged());
  EXPECT_TRUE(ecu.status().enabled);
}

TEST_F(EcuTest, IgnoringTheEnableDropsOutWithoutAFaultUntilCleared) {
  cycle(engaged());
  ASSERT_TRUE(ecu.status().enabled);
  ecu.ignore_enable(true);
  cycle(engaged());
  EXPECT_FALSE(ecu.status().enabled);
  EXPECT_EQ(ecu.status().faults, 0u);
  EXPECT_EQ(ecu.status().last_event, "ignoring the enable");
  for (int i = 0; i < 5; ++i) cycle(engaged());
  EXPECT_FALSE(ecu.status().enabled) << "enabled on a request it ignores";
  ecu.ignore_enable(false);
  // The release a disengaged ECU needs before enabling again (DBW_EnableCmd has a 20 ms cycle:
  // two control cycles carry one).
  cycle(safety::Actuation{});
  cycle(safety::Actuation{});
  cycle(engaged());
  cycle(engaged());
  EXPECT_TRUE(ecu.status().enabled);
}

// DBW_EnableCmd's comment: "0 releases every actuator to the driver": at once, not after the
// enable times out (a simulated ECU that waited kept DbwEnabled=1 for 3.4 s of EnableRequest=0).
TEST_F(EcuTest, EnableRequestZeroReleasesAtOnce) {
  for (int i = 0; i < 6; ++i) cycle(engaged(0.2, 1.0));
  ASSERT_TRUE(ecu.status().enabled);
  cycle({});  // one frame set with EnableRequest=0 (DBW_EnableCmd is due on even cycles)
  EXPECT_FALSE(ecu.status().enabled);
  EXPECT_EQ(ecu.status().state, EcuState::kStandby);
  EXPECT_EQ(ecu.reported_faults(), 0U);  // a release is not a fault
  const auto r = ecu.request();
  EXPECT_FALSE(r.steer_active);
  EXPECT_FALSE(r.long_active);
  EXPECT_FALSE(r.brake_active);
  cycle(engaged());
  cycle(engaged());  // asking again engages again (the release was the 0 -> 1 edge)
  EXPECT_TRUE(ecu.status().enabled);
}

// The release must not wait for update(): between two ticks a released ECU actuates nothing.
TEST_F(EcuTest, EnableRequestZeroReleasesOnTheFrame) {
  for (int i = 0; i < 6; ++i) cycle(engaged());
  ASSERT_TRUE(ecu.status().enabled);
  Collect sink;
  encoder.encode({}, {now, tick++}, sink);
  for (const auto& f : sink.frames) ecu.on_frame(f, now);
  EXPECT_FALSE(ecu.status().enabled);
  EXPECT_FALSE(ecu.request().steer_active);
}

// "The ECU engages only while this arrives on time with a valid counter and checksum and
// EnableRequest=1": a frame out of counter sequence is not a valid command, in any state.
TEST_F(EcuTest, FrameOutOfCounterSequenceIsNotApplied) {
  for (int i = 0; i < 5; ++i) cycle({});
  // Another sender's enable frame repeating the daemon's last counter: must not engage.
  Collect sink;
  encoder.encode(engaged(), {now, tick - 1}, sink);  // same cycle = same counters as before
  for (const auto& f : sink.frames) ecu.on_frame(f, now);
  ecu.update(now, {});
  EXPECT_FALSE(ecu.status().enabled);
  EXPECT_GE(ecu.status().commands_bad_counter, 1U);
  EXPECT_FALSE(ecu.request().steer_active);
}

// A frame out of sequence refreshes no timeout: a stuck sender repeating one frame (the same
// counter every time) lets the ECU time out instead of holding it enabled.
TEST_F(EcuTest, RepeatedFrameDoesNotHoldTheEnable) {
  for (int i = 0; i < 6; ++i) cycle(engaged());  // the next cycle carries DBW_EnableCmd
  ASSERT_TRUE(ecu.status().enabled);
  Collect sink;
  encoder.encode(engaged(), {now, tick++}, sink);
  for (int i = 0; i < 30; ++i) {  // 300 ms of the same frames
    for (const auto& f : sink.frames) ecu.on_frame(f, now);
    now += kPeriod;
    ecu.update(now, {});
  }
  EXPECT_FALSE(ecu.status().enabled);
  EXPECT_NE(ecu.reported_faults(), 0U);
}

// Values of a frame that is not applied (wrong counter) never reach the actuators later.
TEST_F(EcuTest, RejectedFrameValuesAreNeverUsed) {
  for (int i = 0; i < 6; ++i) cycle({});
  Collect forged;
  encoder.encode(engaged(0.5), {now, tick - 1}, forged);  // repeats the counters: rejected
  for (const auto& f : forged.frames) {
    if (f.id == 0x061) ecu.on_frame(f, now);  // only the steering command
  }
  Collect good;
  encoder.encode(engaged(0.1), {now, tick++}, good);
  for (const auto& f : good.frames) {
    if (f.id != 0x061) ecu.on_frame(f, now);  // a valid enable, no new steering command
  }
  now += kPeriod;
  ecu.update(now, {});
  ASSERT_TRUE(ecu.status().enabled);
  EXPECT_GT(std::abs(ecu.request().steer_angle_rad - 0.5), 0.1)
      << "the rejected 0.5 rad steering command was applied";
}

TEST_F(EcuTest, SimulatorReportsDecodeToTheGroundTruth) {
  SimOptions options;
  options.initial_gear = Gear::kDrive;
  Simulator sim(profile.car, options, now);
  vehicle_adapter::FeedbackDecoder decoder(profile.car);
  std::vector<dbc::CanFrame> out;
  std::map<std::uint32_t, int> per_id;
  // 1 s of engaged driving with 1 m/s^2, the daemon's frames at 10 ms, the sim at 1 ms.
  for (int ms = 1; ms <= 1000; ++ms) {
    const std::int64_t t = now + ms * 1'000'000LL;
    if (ms % 10 == 0) {
      Collect sink;
      encoder.encode(engaged(0.05, 1.0), {t, tick++}, sink);
      for (const auto& f : sink.frames) sim.on_frame(f, t);
    }
    out.clear();
    sim.advance(t, out);
    for (const auto& f : out) {
      ++per_id[f.id];
      const auto event = decoder.decode(f, t);
      ASSERT_TRUE(event.has_value());
      ASSERT_TRUE(event->checksum_ok);
    }
  }
  EXPECT_NEAR(per_id[0x100], 100, 1);  // 10 ms
  EXPECT_NEAR(per_id[0x101], 50, 1);   // 20 ms
  EXPECT_NEAR(per_id[0x104], 20, 1);   // 50 ms
  EXPECT_TRUE(decoder.report().dbw_enabled);
  EXPECT_GT(sim.vehicle().speed_mps, 0.3);
  EXPECT_NEAR(decoder.report().speed_mps, sim.vehicle().speed_mps, 0.1);
  EXPECT_NEAR(decoder.report().steer_angle_rad, sim.vehicle().steer_rad, 0.01);
  EXPECT_EQ(decoder.report().gear, safety::Gear::kDrive);
  const auto state = sim.state_json();
  EXPECT_EQ(state["ecu"]["state"], "enabled");
  EXPECT_EQ(state["gear"], "drive");
}

TEST_F(EcuTest, SimulatorFaultInjectionRequests) {
  Simulator sim(profile.car, {}, now);
  std::vector<dbc::CanFrame> out;
  EXPECT_FALSE(sim.handle({{"cmd", "bogus"}}, now)["ok"].get<bool>());
  EXPECT_FALSE(sim.handle({{"cmd", "override"}, {"steer_torque_nm", "x"}}, now)["ok"].get<bool>());
  EXPECT_FALSE(sim.handle({{"cmd", "silence"}, {"message", "Nope"}}, now)["ok"].get<bool>());

  ASSERT_TRUE(sim.handle({{"cmd", "silence"}, {"duration_s", 0.1}}, now)["ok"].get<bool>());
  sim.advance(now + 50'000'000, out);
  EXPECT_TRUE(out.empty());
  sim.advance(now + 150'000'000, out);
  EXPECT_FALSE(out.empty());  // silence expired

  out.clear();
  ASSERT_TRUE(sim.handle({{"cmd", "bad_checksum"}, {"message", "DBW_SpeedReport"}, {"frames", 2}},
                         now)["ok"]
                  .get<bool>());
  ASSERT_TRUE(sim.handle({{"cmd", "error_frames"}, {"count", 3}}, now)["ok"].get<bool>());
  vehicle_adapter::FeedbackDecoder decoder(profile.car);
  int bad = 0, errors = 0;
  for (int ms = 151; ms < 200; ++ms) {
    sim.advance(now + ms * 1'000'000LL, out);
  }
  for (const auto& f : out) {
    if (f.error) {
      ++errors;
      continue;
    }
    const auto e = decoder.decode(f, 0);
    if (e && !e->checksum_ok) ++bad;
  }
  EXPECT_EQ(bad, 2);
  EXPECT_EQ(errors, 3);

  // `out` keeps the frames before the injection: the repeat is relative to the last one.
  ASSERT_TRUE(sim.handle({{"cmd", "bad_counter"}, {"message", "DBW_SteeringReport"}}, now)["ok"]
                  .get<bool>());
  for (int ms = 200; ms < 260; ++ms) sim.advance(now + ms * 1'000'000LL, out);
  int repeats = 0;
  std::optional<std::uint32_t> last;
  for (const auto& f : out) {
    const auto e = decoder.decode(f, 0);
    if (!e || e->message != 0) continue;
    if (last && e->counter == *last) ++repeats;
    last = e->counter;
  }
  EXPECT_EQ(repeats, 1);

  ASSERT_TRUE(sim.handle({{"cmd", "set_state"}, {"gear", "drive"}, {"speed_mps", 8.0}}, now)["ok"]
                  .get<bool>());
  EXPECT_EQ(sim.vehicle().speed_mps, 8.0);
  EXPECT_EQ(sim.handle({{"cmd", "state"}}, now)["state"]["gear"], "drive");
}

// An ECU fault kind the profile's reports cannot show would be an injection nobody sees.
TEST_F(EcuTest, EcuFaultOfAKindNoReportCarriesIsRefused) {
  Simulator sim(profile.car, {}, now);
  const auto reply = sim.handle({{"cmd", "ecu_fault"}, {"kind", "generic"}}, now);
  ASSERT_FALSE(reply["ok"].get<bool>());
  const std::string error = reply["error"].get<std::string>();
  EXPECT_NE(error.find("fault kind 'generic'"), std::string::npos) << error;
  EXPECT_NE(error.find("steer, accel, brake, gear"), std::string::npos) << error;
  EXPECT_FALSE(sim.handle({{"cmd", "ecu_fault"}, {"kind", "nope"}}, now)["ok"].get<bool>());

  ASSERT_TRUE(sim.handle({{"cmd", "ecu_fault"}, {"kind", "steer"}}, now)["ok"].get<bool>());
  std::vector<dbc::CanFrame> out;
  sim.advance(now + 30'000'000, out);
  vehicle_adapter::FeedbackDecoder decoder(profile.car);
  for (const auto& f : out) (void)decoder.decode(f, 0);
  EXPECT_TRUE(decoder.report().dbw_fault);
}

TEST_F(EcuTest, ProtocolErrorFramesCarryNoStateChange) {
  Simulator sim(profile.car, {}, now);
  EXPECT_FALSE(
      sim.handle({{"cmd", "error_frames"}, {"kind", "protocol"}, {"state", "bus_off"}}, now)["ok"]
          .get<bool>());
  EXPECT_FALSE(sim.handle({{"cmd", "error_frames"}, {"kind", "noise"}}, now)["ok"].get<bool>());
  ASSERT_TRUE(sim.handle({{"cmd", "error_frames"}, {"kind", "protocol"}, {"count", 4}}, now)["ok"]
                  .get<bool>());
  std::vector<dbc::CanFrame> out;
  sim.advance(now + 1'000'000, out);
  int errors = 0;
  for (const auto& f : out) {
    if (!f.error) continue;
    ++errors;
    EXPECT_EQ(can::next_bus_state(can::BusState::kErrorActive, f), can::BusState::kErrorActive);
    EXPECT_FALSE(can::decode_error_frame(f).new_state.has_value());
  }
  EXPECT_EQ(errors, 4);
}

}  // namespace
}  // namespace zeus::sim_vehicle
