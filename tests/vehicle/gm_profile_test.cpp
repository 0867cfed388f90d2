// The gm_global_a profile on opendbc's GM powertrain DBC (label corpus): whitelist, openpilot's
// checksum formulas re-derived independently here, the torque hook's limits, report decoding.
#include <gtest/gtest.h>

#include <filesystem>
#include <vector>

#include "test_util.hpp"
#include "zeus/dbc/codec.hpp"
#include "zeus/testing/frame_collector.hpp"
#include "zeus/vehicle/ecu.hpp"
#include "zeus/vehicle_adapter/decoder.hpp"
#include "zeus/vehicle_adapter/encoder.hpp"

namespace zeus::vehicle {
namespace {

using vehicle_adapter::FeedbackDecoder;
using vehicle_adapter::ProfileEncoder;
using vehicle_adapter::SafetyProfile;

constexpr safety::TimeNs kPeriod = 10 * safety::kMillisecond;

using Collect = ::zeus::testing::FrameCollector;

class GmProfile : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(testing::gm_dbc())) {
      GTEST_SKIP() << "opendbc GM DBC not found at " << testing::gm_dbc()
                   << " (shared corpus ../shared/data absent)";
    }
    LoadOptions options;
    options.dbc_override = testing::gm_dbc();
    auto loaded = vehicle_adapter::load_profile(testing::gm_yaml(), options);
    ASSERT_TRUE(loaded.ok()) << loaded.error_message();
    profile = std::make_unique<SafetyProfile>(std::move(loaded).value());
  }

  std::uint64_t signal(const dbc::CanFrame& f, const char* name) const {
    const auto& m = *profile->car.dbc->find_message(f.id);
    const auto i = *m.signal_index(name);
    return dbc::extract_raw(m, i, f.payload()) &
           ((m.signals[i].length >= 64) ? ~0ULL : ((1ULL << m.signals[i].length) - 1));
  }

  std::unique_ptr<SafetyProfile> profile;
};

TEST_F(GmProfile, WhitelistIsTheThreeOpenpilotCommandMessages) {
  const auto tx = profile->tx_whitelist();
  ASSERT_EQ(tx.size(), 3U);
  EXPECT_EQ(tx[0].id, 0x180U);
  EXPECT_EQ(tx[0].len, 4U);
  EXPECT_EQ(tx[1].id, 0x2CBU);
  EXPECT_EQ(tx[1].len, 8U);
  EXPECT_EQ(tx[2].id, 0x315U);
  EXPECT_EQ(tx[2].len, 5U);
  EXPECT_NE(profile->car.find_report("ECMPRDNL2"), nullptr);
  EXPECT_EQ(profile->car.tx_timing, TxTiming::kPeriodic);  // GM ECUs check the cycle time
}

TEST_F(GmProfile, ChecksumsFollowOpenpilotsFormulas) {
  auto encoder = ProfileEncoder::create(*profile, kPeriod);
  ASSERT_TRUE(encoder.ok()) << encoder.error_message();
  safety::Actuation a;
  a.enable = true;
  a.steer_torque = 10;  // what the core's torque rule gives first from 0
  a.accel_mps2 = -2.0;  // regen at its limit, 1 m/s^2 of friction brake
  int lkas = 0, gas = 0, brake = 0;
  for (std::uint64_t cycle = 0; cycle < 40; ++cycle) {
    Collect sink;
    encoder->encode(a, {static_cast<safety::TimeNs>(cycle) * kPeriod, cycle}, sink);
    for (const auto& f : sink.frames) {
      const auto idx = signal(f, "RollingCounter");
      if (f.id == 0x180) {
        ++lkas;
        const auto active = signal(f, "LKASteeringCmdActive");
        const auto steer = signal(f, "LKASteeringCmd");
        EXPECT_EQ(active, 1U);
        EXPECT_EQ(steer, 10U);
        EXPECT_EQ(signal(f, "LKASteeringCmdChecksum"),
                  (0x1000 - (active << 11) - (steer & 0x7FF) - idx) & 0xFFF);
      } else if (f.id == 0x2CB) {
        ++gas;
        const std::uint64_t expected = (((0xFFU - f.data[1]) & 0xFFU) << 16) |
                                       (((0xFFU - f.data[2]) & 0xFFU) << 8) |
                                       ((0x100U - f.data[3] - idx) & 0xFFU);
        EXPECT_EQ(signal(f, "GasRegenChecksum"), expected);
        EXPECT_EQ(signal(f, "GasRegenCmd"), 1404U);  // MAX_ACC_REGEN
        EXPECT_EQ(signal(f, "GasRegenCmdActive"), 1U);
      } else if (f.id == 0x315) {
        ++brake;
        const auto mode = signal(f, "FrictionBrakeMode");
        const auto cmd = signal(f, "FrictionBrakeCmd");  // 12-bit two's complement
        EXPECT_EQ(mode, 10U);
        EXPECT_EQ(cmd, (0x1000U - 133U) & 0xFFFU);  // 1 of 3 m/s^2 -> 133 of 400, negated
        EXPECT_EQ(signal(f, "FrictionBrakeChecksum"),
                  (0x10000 - (mode << 12) - cmd - idx) & 0xFFFF);
      }
    }
  }
  EXPECT_EQ(lkas, 20);  // 20 ms
  EXPECT_EQ(gas, 10);   // 40 ms
  EXPECT_EQ(brake, 10);
}

TEST_F(GmProfile, TheHookConfiguresTheCoresTorqueRule) {
  // The rule itself is the safety core's (tests/safety/steer_torque_test.cpp); the profile only
  // supplies panda's GM numbers and the torque message's period (rate limits are per frame).
  ASSERT_TRUE(profile->limits.steer_torque.has_value());
  const auto& t = *profile->limits.steer_torque;
  EXPECT_EQ(t.kp_per_rad, 150.0);
  EXPECT_EQ(t.max_torque, 300.0);
  EXPECT_EQ(t.max_rate_up, 10.0);
  EXPECT_EQ(t.max_rate_down, 15.0);
  EXPECT_EQ(t.driver_allowance, 65.0);
  EXPECT_EQ(t.driver_factor, 4.0);
  EXPECT_EQ(t.driver_torque_per_nm, 100.0);
  EXPECT_EQ(t.frame_period_ns, 20 * safety::kMillisecond);  // ASCMLKASteeringCmd's cycle
  EXPECT_EQ(profile->limits.propulsion_min_mps2, -1.0);
}

TEST_F(GmProfile, TheEncoderWritesTheCoresTorqueAsIs) {
  auto encoder = ProfileEncoder::create(*profile, kPeriod);
  ASSERT_TRUE(encoder.ok());
  safety::Actuation a;
  a.enable = true;
  for (const double torque : {300.0, -300.0, 123.0, -1.0, 0.0}) {
    a.steer_torque = torque;
    // Pure: the same actuation gives the same frame, whatever came before.
    for (int repeat = 0; repeat < 2; ++repeat) {
      Collect sink;
      encoder->encode(a, {0, 0}, sink);
      ASSERT_FALSE(sink.frames.empty());
      const auto raw = signal(sink.frames.front(), "LKASteeringCmd");
      const auto value =
          raw >= 1024 ? static_cast<std::int64_t>(raw) - 2048 : static_cast<std::int64_t>(raw);
      EXPECT_EQ(value, static_cast<std::int64_t>(torque));
    }
  }
  // Nothing actuated: no torque and the active bit off, whatever the actuation carries.
  a.enable = false;
  a.steer_torque = 200;
  Collect sink;
  encoder->encode(a, {0, 100}, sink);
  EXPECT_EQ(signal(sink.frames.front(), "LKASteeringCmd"), 0U);
  EXPECT_EQ(signal(sink.frames.front(), "LKASteeringCmdActive"), 0U);
}

TEST_F(GmProfile, ReportsDecodeInSiUnits) {
  ReportFrameEncoder ecu(profile->car);
  FeedbackDecoder decoder(profile->car);
  ReportValues v{};
  v[static_cast<std::size_t>(ReportQuantity::kSpeed)] = 13.4112;  // 30 mph
  v[static_cast<std::size_t>(ReportQuantity::kSteerAngle)] = -1.0;
  v[static_cast<std::size_t>(ReportQuantity::kDriverTorque)] = 2.5;
  v[static_cast<std::size_t>(ReportQuantity::kBrakePedal)] = 0.5;
  v[static_cast<std::size_t>(ReportQuantity::kGear)] = 4.0;
  v[static_cast<std::size_t>(ReportQuantity::kDbwEnabled)] = 1.0;
  v[static_cast<std::size_t>(ReportQuantity::kWheelSpeedRL)] = 13.0;
  for (std::size_t i = 0; i < profile->car.reports.size(); ++i) {
    ASSERT_TRUE(decoder.decode(ecu.encode(i, v, 0, i % 4), 7).has_value());
  }
  const auto& r = decoder.report();
  EXPECT_NEAR(r.speed_mps, 13.4112, 0.005);
  EXPECT_NEAR(r.steer_angle_rad, -1.0, 0.0011);  // 0.0625 deg resolution
  EXPECT_NEAR(r.driver_torque_nm, 2.5, 0.01);
  EXPECT_NEAR(r.brake_pedal, 0.5, 0.003);
  EXPECT_NEAR(r.wheel_speed_mps[2], 13.0, 0.01);
  EXPECT_TRUE(r.has_wheel_speeds);
  EXPECT_EQ(r.gear, safety::Gear::kDrive);
  EXPECT_TRUE(r.dbw_enabled);

  // PRNDL2 6 is "L": still a forward gear.
  const auto* prndl = profile->car.find_report("ECMPRDNL2");
  auto frame = ecu.encode(static_cast<std::size_t>(prndl - profile->car.reports.data()), v, 0, 0);
  const auto& m = *prndl->message;
  dbc::insert_raw(m, *m.signal_index("PRNDL2"), 6, frame.payload());
  ASSERT_TRUE(decoder.decode(frame, 8).has_value());
  EXPECT_EQ(decoder.report().gear, safety::Gear::kDrive);
}

}  // namespace
}  // namespace zeus::vehicle
