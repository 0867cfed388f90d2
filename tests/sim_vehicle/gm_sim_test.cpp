// The simulator on the gm_global_a profile (opendbc DBC, label corpus), driven through the
// real safety core: its torque rule closes the loop on the simulated angle, gas/regen and
// friction brake move the car, and every frame passes the core's TX decode check.
#include <gtest/gtest.h>

#include <filesystem>
#include <vector>

#include "zeus/safety/core.hpp"
#include "zeus/sim_vehicle/simulator.hpp"
#include "zeus/vehicle_adapter/decoder.hpp"
#include "zeus/vehicle_adapter/encoder.hpp"
#include "zeus/vehicle_adapter/profile.hpp"
#include "zeus/vehicle_adapter/tx_decoder.hpp"

namespace zeus::sim_vehicle {
namespace {

TEST(GmSimulator, TorqueSteeringAndLongitudinalFollowTheCore) {
  const auto dbc =
      std::filesystem::path(ZEUS_SHARED_DATA) / "dbc/opendbc_gm/gm_global_a_powertrain.dbc";
  if (!std::filesystem::exists(dbc)) GTEST_SKIP() << "opendbc GM DBC not found at " << dbc;
  vehicle::LoadOptions options;
  options.dbc_override = dbc;
  auto loaded = vehicle_adapter::load_profile(
      std::filesystem::path(ZEUS_SOURCE_DIR) / "daemon/profiles/gm_global_a.yaml", options);
  ASSERT_TRUE(loaded.ok()) << loaded.error_message();
  const auto profile = std::move(loaded).value();
  // The real chain: feedback decoder -> safety core (torque rule, TX decode check) -> encoder.
  auto encoder = std::move(vehicle_adapter::ProfileEncoder::create(profile, 10'000'000)).value();
  const vehicle_adapter::ProfileCommandDecoder command_decoder(profile.car);
  vehicle_adapter::FeedbackDecoder decoder(profile.car);
  safety::Config config = profile.core_config(10 * safety::kMillisecond);
  config.encoder = &encoder;
  config.decoder = &command_decoder;
  ASSERT_TRUE(safety::validate(config).ok());
  safety::State state;
  std::vector<safety::RxEvent> events;
  SimOptions sim_options;
  sim_options.initial_gear = Gear::kDrive;
  const std::int64_t t0 = 1'000'000'000;
  Simulator sim(profile.car, sim_options, t0);

  double steer_rad = 1.0;  // steering-wheel rad: ~0.06 rad at the road wheels
  double accel_mps2 = 1.0;
  std::vector<dbc::CanFrame> out;
  std::uint64_t tick = 0;
  const auto control_step = [&](std::int64_t t) {
    safety::Inputs inputs;
    inputs.report = decoder.report();
    inputs.rx_events = events;
    safety::Command command;
    command.stamp_ns = t;
    command.steer_angle_rad = steer_rad;
    command.accel_mps2 = accel_mps2;
    inputs.command = command;
    std::vector<safety::Request> requests;
    if (state.mode == safety::Mode::kStandby && state.cycle > 20) {
      requests.push_back(safety::Request::kArm);
    } else if (state.mode == safety::Mode::kArmed) {
      requests.push_back(safety::Request::kEngage);
    }
    inputs.requests = requests;
    const auto result = safety::step(config, state, inputs, t);
    state = result.state;
    events.clear();
    EXPECT_FALSE(result.outputs.faults.any()) << "cycle " << state.cycle;
    for (const auto& f : result.outputs.frames) sim.on_frame(f, t);
  };
  const auto run = [&](int ms) {
    for (int i = 1; i <= ms; ++i) {
      const std::int64_t t = t0 + static_cast<std::int64_t>(tick) * 1'000'000;
      ++tick;
      if (tick % 10 == 0) control_step(t);
      out.clear();
      sim.advance(t, out);
      for (const auto& f : out) {
        if (auto event = decoder.decode(f, t)) events.push_back(*event);
      }
    }
  };
  run(3000);
  EXPECT_EQ(state.mode, safety::Mode::kEngaged);
  EXPECT_TRUE(sim.ecu().status().enabled);
  EXPECT_TRUE(decoder.report().dbw_enabled);
  // The proportional torque loop brings the measured angle close to the target.
  EXPECT_NEAR(decoder.report().steer_angle_rad, 1.0, 0.1);
  EXPECT_GT(sim.vehicle().speed_mps, 1.5);
  EXPECT_NEAR(decoder.report().speed_mps, sim.vehicle().speed_mps, 0.1);

  steer_rad = 0.0;
  accel_mps2 = -2.5;  // regen to -1, friction brake the rest
  run(4000);
  EXPECT_EQ(sim.vehicle().speed_mps, 0.0);
  EXPECT_GT(sim.state_json()["request"]["brake_decel_mps2"].get<double>(), 1.0);
  EXPECT_EQ(decoder.report().gear, safety::Gear::kDrive);  // no gear command on this car
}

}  // namespace
}  // namespace zeus::sim_vehicle
