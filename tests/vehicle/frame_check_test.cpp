// The safety core's TX decode check with the real profiles: both profiles' encoders pass it
// over many random actuations (rounding, values at the limits and the DBC range ends), it
// sees a saturated signal, and a profile whose YAML scale is wrong FAULTs through step().
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <vector>

#include "test_util.hpp"
#include "zeus/dbc/codec.hpp"
#include "zeus/dbc/integrity.hpp"
#include "zeus/safety/core.hpp"
#include "zeus/testing/frame_collector.hpp"
#include "zeus/vehicle/ecu.hpp"
#include "zeus/vehicle_adapter/decoder.hpp"
#include "zeus/vehicle_adapter/encoder.hpp"
#include "zeus/vehicle_adapter/tx_decoder.hpp"

namespace zeus::vehicle {
namespace {

using vehicle_adapter::FeedbackDecoder;
using vehicle_adapter::ProfileCommandDecoder;
using vehicle_adapter::ProfileEncoder;
using vehicle_adapter::SafetyProfile;

constexpr safety::TimeNs kPeriod = 10 * safety::kMillisecond;
using Collect = ::zeus::testing::FrameCollector;

std::optional<SafetyProfile> gm_profile() {
  if (!std::filesystem::exists(testing::gm_dbc())) return std::nullopt;
  LoadOptions options;
  options.dbc_override = testing::gm_dbc();
  return testing::load_or_die(testing::gm_yaml(), options);
}

// A value in [lo, hi]: often exactly an end, sometimes a tie of a raw step, else uniform.
double pick(std::mt19937_64& rng, double lo, double hi, double step) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double r = unit(rng);
  if (r < 0.1) return lo;
  if (r < 0.2) return hi;
  const double v = lo + (hi - lo) * unit(rng);
  if (r < 0.4) {
    const double tie = (std::floor(v / step) + 0.5) * step;  // half-way between two raw steps
    return std::clamp(tie, lo, hi);
  }
  return v;
}

// Everything the core can ask for within the profile's limits.
safety::Actuation random_actuation(const SafetyProfile& p, std::mt19937_64& rng) {
  const auto& l = p.limits;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  safety::Actuation a;
  a.enable = unit(rng) < 0.8;
  a.steer_angle_rad = pick(rng, -l.steer_angle_max_rad, l.steer_angle_max_rad, 1e-4);
  a.accel_mps2 = pick(rng, l.accel_min_mps2, l.accel_max_mps2, 1e-3);
  a.brake_decel_mps2 = unit(rng) < 0.5 ? 0.0 : pick(rng, 0.0, l.brake_decel_max_mps2, 1e-3);
  a.brake_hold = a.enable && unit(rng) < 0.2;
  a.gear = static_cast<safety::Gear>(static_cast<int>(unit(rng) * safety::kGearCount) %
                                     safety::kGearCount);
  if (l.steer_torque) {
    const double max = l.steer_torque->max_torque;
    a.steer_torque = std::round(pick(rng, -max, max, 1.0));  // the core's torques are whole
  }
  return a;
}

// Encodes `a` on every message's cycle and decode-checks each frame; returns the frame count.
std::uint64_t check_all_frames(const SafetyProfile& p, const safety::Actuation& a,
                               std::uint64_t cycle) {
  const auto encoder = ProfileEncoder::create(p, kPeriod);
  EXPECT_TRUE(encoder.ok());
  const ProfileCommandDecoder decoder(p.car);
  Collect sink;
  encoder->encode(a, {0, cycle}, sink);
  for (const auto& f : sink.frames) {
    const auto decoded = decoder.decode(f);
    EXPECT_TRUE(decoded.has_value()) << std::hex << f.id;
    if (!decoded) continue;
    EXPECT_TRUE(decoded->intact) << std::hex << f.id;
    EXPECT_TRUE(safety::matches(*decoded, a, p.limits))
        << p.car.name << " 0x" << std::hex << f.id << std::dec << " enable " << a.enable
        << " steer " << a.steer_angle_rad << " accel " << a.accel_mps2 << " brake "
        << a.brake_decel_mps2 << " torque " << a.steer_torque;
  }
  return sink.frames.size();
}

void no_false_positives(const SafetyProfile& p) {
  std::mt19937_64 rng(20260311);
  std::uint64_t frames = 0;
  for (std::uint64_t i = 0; i < 20000 && !::testing::Test::HasFailure(); ++i) {
    frames += check_all_frames(p, random_actuation(p, rng), i);
  }
  EXPECT_GE(frames, 20000U);
}

TEST(FrameCheck, ZeusDbwFramesAlwaysSayTheActuation) {
  no_false_positives(testing::load_or_die(testing::zeus_dbw_yaml()));
}

TEST(FrameCheck, GmFramesAlwaysSayTheActuation) {
  const auto p = gm_profile();
  if (!p) GTEST_SKIP() << "opendbc GM DBC not found at " << testing::gm_dbc();
  no_false_positives(*p);
}

// The check is not vacuous: what a signal cannot carry is a mismatch.
void expect_mismatch(const SafetyProfile& p, const safety::Actuation& a, std::uint32_t id) {
  const auto encoder = ProfileEncoder::create(p, kPeriod);
  ASSERT_TRUE(encoder.ok());
  const ProfileCommandDecoder decoder(p.car);
  Collect sink;
  encoder->encode(a, {0, 0}, sink);
  bool seen = false;
  for (const auto& f : sink.frames) {
    if (f.id != id) continue;
    seen = true;
    const auto decoded = decoder.decode(f);
    ASSERT_TRUE(decoded.has_value());
    EXPECT_FALSE(safety::matches(*decoded, a, p.limits)) << std::hex << id;
  }
  EXPECT_TRUE(seen) << std::hex << id;
}

TEST(FrameCheck, SaturatedSignalsAndTableEndsAreMismatches) {
  const auto dbw = testing::load_or_die(testing::zeus_dbw_yaml());
  safety::Actuation a;
  a.enable = true;
  a.steer_angle_rad = 1.2;  // DBC range [-1, 1]
  expect_mismatch(dbw, a, 0x061);
  a.steer_angle_rad = 0.0;
  a.brake_decel_mps2 = 10.5;  // DBC range [0, 10]
  expect_mismatch(dbw, a, 0x063);

  const auto gm = gm_profile();
  if (!gm) GTEST_SKIP() << "opendbc GM DBC not found at " << testing::gm_dbc();
  safety::Actuation b;
  b.enable = true;
  b.steer_torque = 1100;  // 11-bit signed: at most 1023
  expect_mismatch(*gm, b, 0x180);
  b.steer_torque = 0;
  b.accel_mps2 = 2.5;  // the gas table ends at 2 m/s^2
  expect_mismatch(*gm, b, 0x2CB);
  b.accel_mps2 = -4.5;  // -1 regen, 3.5 friction: the brake table ends at 3 m/s^2
  expect_mismatch(*gm, b, 0x315);
}

TEST(FrameCheck, ToleranceIsHalfARawStep) {
  const auto dbw = testing::load_or_die(testing::zeus_dbw_yaml());
  const ProfileCommandDecoder decoder(dbw.car);
  const auto* steer = dbw.car.find_command("DBW_SteeringCmd");
  const auto index = static_cast<std::size_t>(steer - dbw.car.commands.data());
  EXPECT_NEAR(decoder.tolerance(index, 0), 0.5e-4, 1e-11);  // SteerAngleCmd: 0.0001 rad
  EXPECT_NEAR(decoder.tolerance(index, 2), 0.5, 1e-9);      // SteerCmdActive: one bit
  const auto* gear = dbw.car.find_command("DBW_GearCmd");
  EXPECT_EQ(decoder.tolerance(static_cast<std::size_t>(gear - dbw.car.commands.data()), 0), 0.0);

  const auto gm = gm_profile();
  if (!gm) GTEST_SKIP() << "opendbc GM DBC not found at " << testing::gm_dbc();
  const ProfileCommandDecoder gm_decoder(gm->car);
  const auto* brake = gm->car.find_command("EBCMFrictionBrakeCmd");
  const auto b = static_cast<std::size_t>(brake - gm->car.commands.data());
  EXPECT_NEAR(gm_decoder.tolerance(b, 1), 0.5 * 3.0 / 400.0, 1e-9);  // 400 counts for 3 m/s^2
  const auto* gas = gm->car.find_command("ASCMGasRegenCmd");
  const auto g = static_cast<std::size_t>(gas - gm->car.commands.data());
  EXPECT_NEAR(gm_decoder.tolerance(g, 3), 0.5 * 2.0 / 1024.0, 1e-9);  // steepest: gas segment
}

TEST(FrameCheck, AConstantThatDoesNotHoldOrABadChecksumIsNotIntact) {
  const auto dbw = testing::load_or_die(testing::zeus_dbw_yaml());
  const auto encoder = ProfileEncoder::create(dbw, kPeriod);
  ASSERT_TRUE(encoder.ok());
  const ProfileCommandDecoder decoder(dbw.car);
  const auto* accel = dbw.car.find_command("DBW_AccelCmd");
  const auto index = static_cast<std::size_t>(accel - dbw.car.commands.data());
  const auto good = encoder->encode_message(index, CommandValues{}, 0);
  ASSERT_TRUE(decoder.decode(good)->intact);
  // LongMode 1 (follow TorqueCmd) where the profile says 0, with a valid checksum.
  auto mode = good;
  dbc::insert_raw(*accel->message, *accel->message->signal_index("LongMode"), 1, mode.payload());
  ASSERT_TRUE(dbc::apply_integrity(*accel->message, mode, 0).ok());
  EXPECT_FALSE(decoder.decode(mode)->intact);
  auto corrupt = good;
  corrupt.data[7] ^= 0x01;  // the CRC byte
  EXPECT_FALSE(decoder.decode(corrupt)->intact);
  auto shorter = good;
  shorter.len = 7;
  EXPECT_FALSE(decoder.decode(shorter).has_value());
  dbc::CanFrame other;
  other.id = 0x100;  // a report, not a command
  other.len = 8;
  EXPECT_FALSE(decoder.decode(other).has_value());
}

// The real profile through step(): fake ECU feedback in real frames, the real encoder and the
// real decoder.
class Drive {
 public:
  explicit Drive(const SafetyProfile& profile)
      : profile_(profile),
        encoder_(std::move(ProfileEncoder::create(profile, kPeriod)).value()),
        command_decoder_(profile.car),
        reports_(profile.car),
        feedback_(profile.car),
        counters_(profile.car.reports.size(), 0) {
    config_ = profile.core_config(kPeriod);
    config_.encoder = &encoder_;
    config_.decoder = &command_decoder_;
    if (const auto valid = safety::validate(config_); !valid) {
      throw std::runtime_error(valid.error_message());
    }
  }

  const safety::Outputs& step(double steer_rad, std::vector<safety::Request> requests = {}) {
    now_ += kPeriod;
    ReportValues v{};
    v[static_cast<std::size_t>(ReportQuantity::kGear)] = 4.0;  // drive
    v[static_cast<std::size_t>(ReportQuantity::kDbwEnabled)] = enabled_ ? 1.0 : 0.0;
    std::vector<safety::RxEvent> events;
    for (std::size_t i = 0; i < profile_.car.reports.size(); ++i) {
      const auto frame = reports_.encode(i, v, 0, counters_[i]++);
      if (auto e = feedback_.decode(frame, now_)) events.push_back(*e);
    }
    safety::Inputs inputs;
    inputs.report = feedback_.report();
    inputs.rx_events = events;
    inputs.requests = requests;
    safety::Command command;
    command.stamp_ns = now_;
    command.steer_angle_rad = steer_rad;
    inputs.command = command;
    const auto result = safety::step(config_, state_, inputs, now_);
    state_ = result.state;
    out_ = result.outputs;
    enabled_ = out_.actuation.enable;
    return out_;
  }

  safety::Mode mode() const { return state_.mode; }
  const safety::State& state() const { return state_; }

 private:
  const SafetyProfile& profile_;
  ProfileEncoder encoder_;
  ProfileCommandDecoder command_decoder_;
  ReportFrameEncoder reports_;
  FeedbackDecoder feedback_;
  safety::Config config_;
  safety::State state_;
  safety::Outputs out_;
  std::vector<std::uint64_t> counters_;
  safety::TimeNs now_ = safety::kSecond;
  bool enabled_ = false;
};

// Steers toward 0.3 rad; returns the step on which the core faulted, or -1.
int engage_and_steer(const SafetyProfile& profile) {
  Drive drive(profile);
  for (int k = 0; k < 6; ++k) drive.step(0.0);
  drive.step(0.0, {safety::Request::kArm});
  drive.step(0.0, {safety::Request::kEngage});
  EXPECT_EQ(drive.mode(), safety::Mode::kEngaged);
  for (int k = 0; k < 100; ++k) {
    const auto& out = drive.step(0.3);
    if (drive.mode() == safety::Mode::kFault) {
      EXPECT_TRUE(out.faults.has(safety::Fault::kTxMismatch));
      EXPECT_FALSE(out.actuation.enable);
      // Nothing of the wrong frames left: what was sent is the disabled re-encode.
      CommandFrameDecoder ecu(profile.car);
      for (const auto& f : out.frames) {
        const auto rx = ecu.decode(f);
        EXPECT_TRUE(rx.has_value());
        const auto& v = ecu.message_values(rx->message);
        EXPECT_EQ(v[static_cast<std::size_t>(CommandQuantity::kSteerActive)], 0.0);
      }
      return k;
    }
  }
  return -1;
}

TEST(FrameCheck, AProfileWithAWrongScaleFaults) {
  // The signal taken for degrees: every radian is sent as 57.3 "rad", beyond the DBC range.
  testing::TempProfile wrong(testing::zeus_dbw_text_with(
      "SteerAngleCmd: steer_angle_rad",
      "SteerAngleCmd: {from: steer_angle_rad, scale: 0.017453292519943295}"));
  const auto profile = testing::load_or_die(wrong.path());
  const int fault_step = engage_and_steer(profile);
  EXPECT_GE(fault_step, 0) << "the wrong scale never faulted";
  EXPECT_LE(fault_step, 5);  // 1 deg of steering is reached within a few steps
}

TEST(FrameCheck, TheShippedProfileDoesNotFault) {
  EXPECT_EQ(engage_and_steer(testing::load_or_die(testing::zeus_dbw_yaml())), -1);
}

}  // namespace
}  // namespace zeus::vehicle
