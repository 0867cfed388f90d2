// The simulator on the gm_global_a profile (opendbc DBC, label corpus): torque steering through
// the hook closes the loop on the simulated angle, gas/regen and friction brake move the car.
#include <gtest/gtest.h>

#include <filesystem>
#include <vector>

#include "zeus/sim_vehicle/simulator.hpp"
#include "zeus/testing/frame_collector.hpp"
#include "zeus/vehicle/decoder.hpp"
#include "zeus/vehicle/encoder.hpp"

namespace zeus::sim_vehicle {
namespace {

using Collect = ::zeus::testing::FrameCollector;

TEST(GmSimulator, TorqueSteeringAndLongitudinalFollowTheCore) {
  const auto dbc =
      std::filesystem::path(ZEUS_SHARED_DATA) / "dbc/opendbc_gm/gm_global_a_powertrain.dbc";
  if (!std::filesystem::exists(dbc)) GTEST_SKIP() << "opendbc GM DBC not found at " << dbc;
  vehicle::LoadOptions options;
  options.dbc_override = dbc;
  auto loaded = vehicle::load_profile(
      std::filesystem::path(ZEUS_SOURCE_DIR) / "daemon/profiles/gm_global_a.yaml", options);
  ASSERT_TRUE(loaded.ok()) << loaded.error_message();
  const auto profile = std::move(loaded).value();
  auto encoder = std::move(vehicle::ProfileEncoder::create(profile, 10'000'000)).value();
  vehicle::FeedbackDecoder decoder(profile);
  SimOptions sim_options;
  sim_options.initial_gear = Gear::kDrive;
  const std::int64_t t0 = 1'000'000'000;
  Simulator sim(profile, sim_options, t0);

  safety::Actuation a;
  a.enable = true;
  a.steer_angle_rad = 1.0;  // steering-wheel rad: ~0.06 rad at the road wheels
  a.accel_mps2 = 1.0;
  std::vector<dbc::CanFrame> out;
  std::uint64_t tick = 0;
  const auto run = [&](int ms) {
    for (int i = 1; i <= ms; ++i) {
      const std::int64_t t = t0 + static_cast<std::int64_t>(tick) * 1'000'000;
      ++tick;
      if (tick % 10 == 0) {
        encoder.observe(decoder.report());
        Collect sink;
        encoder.encode(a, {t, tick / 10}, sink);
        for (const auto& f : sink.frames) sim.on_frame(f, t);
      }
      out.clear();
      sim.advance(t, out);
      for (const auto& f : out) decoder.decode(f, t);
    }
  };
  run(3000);
  EXPECT_TRUE(sim.ecu().status().enabled);
  EXPECT_TRUE(decoder.report().dbw_enabled);
  // The proportional torque loop brings the measured angle close to the target.
  EXPECT_NEAR(decoder.report().steer_angle_rad, 1.0, 0.1);
  EXPECT_GT(sim.vehicle().speed_mps, 1.5);
  EXPECT_NEAR(decoder.report().speed_mps, sim.vehicle().speed_mps, 0.1);

  a.steer_angle_rad = 0.0;
  a.accel_mps2 = -2.5;  // regen to -1, friction brake the rest
  run(4000);
  EXPECT_EQ(sim.vehicle().speed_mps, 0.0);
  EXPECT_GT(sim.state_json()["request"]["brake_decel_mps2"].get<double>(), 1.0);
  EXPECT_EQ(decoder.report().gear, safety::Gear::kDrive);  // no gear command on this car
}

}  // namespace
}  // namespace zeus::sim_vehicle
