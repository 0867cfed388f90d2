// The zeus_dbw wire format both ways: the daemon's encoder against the ECU-side decoder, and
// the ECU-side report encoder against the daemon's feedback decoder. Counters, checksums and
// cycle times included.
#include <gtest/gtest.h>

#include <vector>

#include "test_util.hpp"
#include "zeus/dbc/integrity.hpp"
#include "zeus/testing/frame_collector.hpp"
#include "zeus/vehicle/ecu.hpp"
#include "zeus/vehicle_adapter/decoder.hpp"
#include "zeus/vehicle_adapter/encoder.hpp"
#include "zeus/vehicle_adapter/tx_decoder.hpp"

namespace zeus::vehicle {
namespace {

using vehicle_adapter::apply_report_values;
using vehicle_adapter::FeedbackDecoder;
using vehicle_adapter::ProfileCommandDecoder;
using vehicle_adapter::ProfileEncoder;

constexpr safety::TimeNs kPeriod = 10 * safety::kMillisecond;

using Collect = ::zeus::testing::FrameCollector;

class ZeusDbwCodec : public ::testing::Test {
 protected:
  vehicle_adapter::SafetyProfile profile = testing::load_or_die(testing::zeus_dbw_yaml());
};

std::size_t idx(CommandQuantity q) {
  return static_cast<std::size_t>(q);
}
std::size_t idx(ReportQuantity q) {
  return static_cast<std::size_t>(q);
}

TEST_F(ZeusDbwCodec, EachMessageAtItsCycleTime) {
  auto encoder = ProfileEncoder::create(profile, kPeriod);
  ASSERT_TRUE(encoder.ok()) << encoder.error_message();
  std::map<std::uint32_t, int> count;
  for (std::uint64_t cycle = 0; cycle < 100; ++cycle) {  // one second
    Collect sink;
    encoder->encode({}, {static_cast<safety::TimeNs>(cycle) * kPeriod, cycle}, sink);
    for (const auto& f : sink.frames) ++count[f.id];
  }
  EXPECT_EQ(count[0x060], 50);   // 20 ms
  EXPECT_EQ(count[0x061], 100);  // 10 ms
  EXPECT_EQ(count[0x062], 100);
  EXPECT_EQ(count[0x063], 50);
  EXPECT_EQ(count[0x064], 20);  // 50 ms
}

TEST_F(ZeusDbwCodec, CyclesNotAMultipleOfThePeriodAreRefused) {
  const auto encoder = ProfileEncoder::create(profile, 3 * safety::kMillisecond);
  ASSERT_FALSE(encoder.ok());
  EXPECT_NE(encoder.error_message().find("DBW_EnableCmd"), std::string::npos);
}

TEST_F(ZeusDbwCodec, CommandsRoundTripThroughTheEcuDecoder) {
  auto encoder = ProfileEncoder::create(profile, kPeriod);
  ASSERT_TRUE(encoder.ok());
  CommandFrameDecoder ecu(profile.car);
  safety::Actuation a;
  a.enable = true;
  a.steer_angle_rad = -0.1234;
  a.accel_mps2 = -2.5;  // below propulsion_min (-1): the brake takes 1.5
  a.brake_hold = false;
  a.gear = safety::Gear::kDrive;
  Collect sink;
  encoder->encode(a, {0, 0}, sink);
  ASSERT_EQ(sink.frames.size(), 5U);
  for (const auto& f : sink.frames) {
    const auto rx = ecu.decode(f);
    ASSERT_TRUE(rx.has_value());
    EXPECT_TRUE(rx->checksum_ok) << std::hex << f.id;
    EXPECT_EQ(rx->counter.value_or(99), 0U);
  }
  const auto& v = ecu.values();
  EXPECT_EQ(v[idx(CommandQuantity::kEnable)], 1.0);
  EXPECT_NEAR(v[idx(CommandQuantity::kSteerAngle)], -0.1234, 1e-4);
  EXPECT_NEAR(v[idx(CommandQuantity::kSteerRateLimit)], 0.6, 0.01);
  EXPECT_NEAR(v[idx(CommandQuantity::kPropulsion)], -1.0, 1e-3);
  EXPECT_NEAR(v[idx(CommandQuantity::kBrakeDecel)], 1.5, 1e-3);
  EXPECT_EQ(v[idx(CommandQuantity::kGear)], 4.0);
}

TEST_F(ZeusDbwCodec, CountersRollPerMessageAndChecksumsMatchCrc8) {
  auto encoder = ProfileEncoder::create(profile, kPeriod);
  ASSERT_TRUE(encoder.ok());
  std::vector<std::uint64_t> steer_counters;
  for (std::uint64_t cycle = 0; cycle < 40; ++cycle) {
    Collect sink;
    encoder->encode({}, {0, cycle}, sink);
    for (const auto& f : sink.frames) {
      // Independent check: CRC-8 SAE J1850 of bytes 0..6 is byte 7.
      EXPECT_EQ(f.data[7], dbc::crc8_j1850({f.data.data(), 7})) << std::hex << f.id;
      if (f.id == 0x061) steer_counters.push_back(f.data[6] & 0x0F);
    }
  }
  ASSERT_EQ(steer_counters.size(), 40U);
  for (std::size_t i = 0; i < steer_counters.size(); ++i) EXPECT_EQ(steer_counters[i], i % 16);
}

TEST_F(ZeusDbwCodec, OutOfRangeValuesSaturate) {
  auto encoder = ProfileEncoder::create(profile, kPeriod);
  ASSERT_TRUE(encoder.ok());
  CommandFrameDecoder ecu(profile.car);
  CommandValues values{};
  values[idx(CommandQuantity::kSteerAngle)] = 7.0;  // DBC range is [-1, 1]
  const auto frame = encoder->encode_message(1, values, 3);
  ASSERT_TRUE(ecu.decode(frame).has_value());
  EXPECT_NEAR(ecu.values()[idx(CommandQuantity::kSteerAngle)], 1.0, 1e-4);
  // The core's TX decode check sees the frame differ from the actuation it was made from.
  safety::Actuation a;
  a.steer_angle_rad = 7.0;
  const auto decoded = ProfileCommandDecoder(profile.car).decode(frame);
  ASSERT_TRUE(decoded.has_value());
  EXPECT_FALSE(safety::matches(*decoded, a, profile.limits));
}

TEST_F(ZeusDbwCodec, ReportsRoundTripIntoTheVehicleReport) {
  ReportFrameEncoder ecu(profile.car);
  FeedbackDecoder decoder(profile.car);
  ReportValues v{};
  v[idx(ReportQuantity::kSpeed)] = -3.21;
  v[idx(ReportQuantity::kSteerAngle)] = 0.25;
  v[idx(ReportQuantity::kSteerRate)] = -0.5;
  v[idx(ReportQuantity::kDriverTorque)] = 1.75;
  v[idx(ReportQuantity::kWheelSpeedRR)] = 12.34;
  v[idx(ReportQuantity::kAccelPedal)] = 0.42;
  v[idx(ReportQuantity::kBrakePedal)] = 0.1;
  v[idx(ReportQuantity::kGear)] = 2.0;  // reverse
  v[idx(ReportQuantity::kDbwEnabled)] = 1.0;
  v[idx(ReportQuantity::kOverrideBrake)] = 1.0;
  const std::uint32_t faults = 1U << static_cast<unsigned>(FaultKind::kCmdTimeout);
  for (std::size_t i = 0; i < profile.car.reports.size(); ++i) {
    const auto frame = ecu.encode(i, v, faults, 5);
    const auto event = decoder.decode(frame, 1000 + static_cast<safety::TimeNs>(i));
    ASSERT_TRUE(event.has_value());
    EXPECT_EQ(event->message, i);
    EXPECT_EQ(event->counter, 5U);
    EXPECT_TRUE(event->checksum_ok);
  }
  const auto& r = decoder.report();
  EXPECT_NEAR(r.speed_mps, -3.21, 0.005);
  EXPECT_NEAR(r.steer_angle_rad, 0.25, 1e-4);
  EXPECT_NEAR(r.steer_rate_radps, -0.5, 1e-3);
  EXPECT_NEAR(r.driver_torque_nm, 1.75, 0.005);
  EXPECT_NEAR(r.wheel_speed_mps[3], 12.34, 0.01);
  EXPECT_TRUE(r.has_wheel_speeds);  // all four mapped: the core cross-checks them
  EXPECT_NEAR(r.accel_pedal, 0.42, 0.001);
  EXPECT_NEAR(r.brake_pedal, 0.1, 0.001);
  EXPECT_EQ(r.gear, safety::Gear::kReverse);
  EXPECT_TRUE(r.dbw_enabled);
  EXPECT_TRUE(r.override_brake);
  EXPECT_FALSE(r.override_steer);
  EXPECT_TRUE(r.dbw_fault);
  EXPECT_NE(r.dbw_fault_bits, 0U);
  EXPECT_EQ(r.stamp_ns, 1005);
}

TEST(WheelSpeeds, AProfileMappingFewerThanFourHasNone) {
  testing::TempProfile file(
      testing::zeus_dbw_text_with("      WheelSpeedRR: wheel_speed_rr_mps\n", ""));
  const auto profile = testing::load_or_die(file.path());
  FeedbackDecoder decoder(profile.car);
  EXPECT_FALSE(decoder.report().has_wheel_speeds);
  safety::VehicleReport report;
  apply_report_values(profile.car, ReportValues{}, report);
  EXPECT_FALSE(report.has_wheel_speeds);
  const auto full = testing::load_or_die(testing::zeus_dbw_yaml());
  apply_report_values(full.car, ReportValues{}, report);
  EXPECT_TRUE(report.has_wheel_speeds);
}

TEST_F(ZeusDbwCodec, CorruptedAndShortFramesAreFlaggedNotApplied) {
  ReportFrameEncoder ecu(profile.car);
  FeedbackDecoder decoder(profile.car);
  ReportValues v{};
  v[idx(ReportQuantity::kSpeed)] = 4.0;
  const auto speed_index = 2U;  // DBW_SpeedReport
  auto frame = ecu.encode(speed_index, v, 0, 1);
  ASSERT_TRUE(decoder.decode(frame, 1).has_value());
  EXPECT_NEAR(decoder.report().speed_mps, 4.0, 0.01);

  auto corrupted = frame;
  corrupted.data[0] ^= 0x10;
  const auto event = decoder.decode(corrupted, 2);
  ASSERT_TRUE(event.has_value());
  EXPECT_FALSE(event->checksum_ok);
  EXPECT_NEAR(decoder.report().speed_mps, 4.0, 0.01);  // corrupted values never applied

  auto short_frame = frame;
  short_frame.len = 5;
  v[idx(ReportQuantity::kSpeed)] = 9.0;
  EXPECT_FALSE(decoder.decode(short_frame, 3).has_value());
  EXPECT_EQ(decoder.malformed(), 1U);
  EXPECT_NE(decoder.last_error().find("DBW_SpeedReport"), std::string::npos);

  dbc::CanFrame other;
  other.id = 0x7AB;
  other.len = 8;
  EXPECT_FALSE(decoder.decode(other, 4).has_value());
}

}  // namespace
}  // namespace zeus::vehicle
