// The TX decode check inside step(): every frame is read back by the profile's decoder and
// must say what the actuation says. A wrong encoder (scale, sign, byte order, gear) faults
// with tx_mismatch and nothing it produced leaves; the step is re-encoded disabled and a
// disabled frame that still mismatches is dropped too.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "rig.hpp"

namespace zeus::safety::test {
namespace {

enum class Wrong { kScale, kSign, kByteOrder, kGear };

// Reverses the steering angle's four bytes (big-endian instead of little-endian).
class SwapSink final : public FrameSink {
 public:
  explicit SwapSink(FrameSink& next) : next_(next) {}
  void send(const dbc::CanFrame& frame) override {
    dbc::CanFrame f = frame;
    if (f.id == kSteerCmdId) std::reverse(f.data.begin() + 4, f.data.begin() + 8);
    next_.send(f);
  }

 private:
  FrameSink& next_;
};

// The rig's encoder with one deliberate mistake, in every mode.
class WrongEncoder final : public CommandEncoder {
 public:
  explicit WrongEncoder(Wrong wrong) : wrong_(wrong) {}
  void encode(const Actuation& a, const TxTick& tick, FrameSink& sink) const override {
    Actuation b = a;
    switch (wrong_) {
      case Wrong::kScale:
        b.steer_angle_rad *= 1.1;
        break;
      case Wrong::kSign:
        b.accel_mps2 = -b.accel_mps2;
        break;
      case Wrong::kGear:
        b.gear = static_cast<Gear>((static_cast<int>(a.gear) + 1) % kGearCount);
        break;
      case Wrong::kByteOrder: {
        SwapSink swapped(sink);
        inner_.encode(b, tick, swapped);
        return;
      }
    }
    inner_.encode(b, tick, sink);
  }

 private:
  Wrong wrong_;
  TestEncoder inner_;
};

// Every frame that left says the step's (disabled) actuation.
void expect_only_true_frames(const Rig& rig) {
  EXPECT_FALSE(rig.out.actuation.enable);
  for (const dbc::CanFrame& f : rig.out.frames) {
    const auto decoded = test_decoder().decode(f);
    ASSERT_TRUE(decoded.has_value());
    EXPECT_TRUE(matches(*decoded, rig.out.actuation, rig.config.limits)) << std::hex << f.id;
  }
}

struct WrongCase {
  Wrong wrong;
  const char* name;
  double steer_rad;
  double accel_mps2;
};

TEST(TxDecode, AWrongEncoderFaultsAndNothingOfItLeaves) {
  const WrongCase cases[] = {
      {Wrong::kScale, "scale", 0.5, 0.0},
      {Wrong::kSign, "sign", 0.0, 1.0},
      {Wrong::kByteOrder, "byte order", 0.5, 0.0},
  };
  for (const WrongCase& c : cases) {
    SCOPED_TRACE(c.name);
    Rig rig;
    WrongEncoder encoder(c.wrong);
    rig.config.encoder = &encoder;
    rig.to_armed();  // disabled frames (angle 0, accel 0) say the same either way
    ASSERT_EQ(rig.mode(), Mode::kArmed);
    EXPECT_FALSE(rig.out.faults.any());
    rig.hold_steer = c.steer_rad;
    rig.hold_accel = c.accel_mps2;
    rig.tick(rig.current(), {Request::kEngage});  // the first actuating step
    EXPECT_TRUE(rig.out.faults.has(Fault::kTxMismatch));
    EXPECT_TRUE(rig.state.latched.has(Fault::kTxMismatch));
    EXPECT_EQ(rig.mode(), Mode::kFault);
    ASSERT_EQ(rig.out.frames.size(), 2u);  // the re-encoded disabled pair
    expect_only_true_frames(rig);
    EXPECT_EQ(rig.state.counters.tx_dropped, 1u);  // the one wrong frame of that step
  }
}

TEST(TxDecode, ADisabledFrameThatStillMismatchesIsNotSent) {
  Rig rig;
  WrongEncoder encoder(Wrong::kGear);  // asks for Park when the core asks for no gear
  rig.config.encoder = &encoder;
  rig.tick();
  EXPECT_TRUE(rig.out.faults.has(Fault::kTxMismatch));
  EXPECT_EQ(rig.mode(), Mode::kFault);
  ASSERT_EQ(rig.out.frames.size(), 1u);  // steering only: the gear frame never leaves
  EXPECT_EQ(rig.out.frames[0].id, kSteerCmdId);
  expect_only_true_frames(rig);
  EXPECT_EQ(rig.state.counters.tx_dropped, 2u);  // first pass and disabled re-encode
  rig.tick(std::nullopt, {Request::kReset});     // the frames still mismatch: FAULT again
  EXPECT_TRUE(rig.out.faults.has(Fault::kTxMismatch));
  EXPECT_EQ(rig.mode(), Mode::kFault);
  ASSERT_EQ(rig.out.frames.size(), 1u);
}

TEST(TxDecode, AFrameTheDecoderDoesNotKnowIsAMismatch) {
  struct Blind final : CommandDecoder {
    std::optional<DecodedCommand> decode(const dbc::CanFrame&) const override {
      return std::nullopt;
    }
  } blind;
  Rig rig;
  rig.config.decoder = &blind;
  rig.tick();
  EXPECT_TRUE(rig.out.faults.has(Fault::kTxMismatch));
  EXPECT_TRUE(rig.out.frames.empty());
}

TEST(TxDecode, ABrokenChecksumOrConstantIsAMismatch) {
  struct Broken final : CommandDecoder {
    std::optional<DecodedCommand> decode(const dbc::CanFrame&) const override {
      DecodedCommand d;
      d.intact = false;
      return d;
    }
  } broken;
  Rig rig;
  rig.config.decoder = &broken;
  rig.tick();
  EXPECT_TRUE(rig.out.faults.has(Fault::kTxMismatch));
  EXPECT_TRUE(rig.out.frames.empty());
}

TEST(TxDecode, WithoutADecoderNothingLeaves) {
  Rig rig;
  rig.config.decoder = nullptr;
  const auto problem = validate(rig.config);
  ASSERT_FALSE(problem.ok());
  EXPECT_NE(problem.error_message().find("decoder: missing"), std::string::npos);
  rig.tick();
  EXPECT_TRUE(rig.out.faults.has(Fault::kTxMismatch));
  EXPECT_TRUE(rig.out.frames.empty());
  EXPECT_EQ(rig.mode(), Mode::kFault);
}

TEST(TxDecode, TheCorrectEncoderNeverMismatches) {
  Rig rig;
  rig.to_engaged();
  for (int i = 0; i < 50; ++i) {
    rig.tick(rig.command(0.3 * std::sin(i * 0.3), 2.0 * std::cos(i * 0.2), i % 7 == 0 ? 1.0 : 0.0));
    ASSERT_FALSE(rig.out.faults.any()) << i;
    ASSERT_EQ(rig.out.frames.size(), 2u);
  }
  EXPECT_EQ(rig.mode(), Mode::kEngaged);
  EXPECT_EQ(rig.state.counters.tx_dropped, 0u);
}

TEST(TxDecode, ToleranceIsInclusiveAndNanNeverMatches) {
  const Limits limits;
  Actuation a;
  a.steer_angle_rad = 0.25;  // exact in binary, so the bounds below are exact too
  const auto one = [&](double value, double tolerance) {
    DecodedCommand d;
    d.values.push_back({TxQuantity::kSteerAngle, value, tolerance});
    return matches(d, a, limits);
  };
  EXPECT_TRUE(one(0.25, 0.0));
  EXPECT_TRUE(one(0.375, 0.125));
  EXPECT_TRUE(one(0.125, 0.125));
  EXPECT_FALSE(one(0.375, 0.0625));
  EXPECT_FALSE(one(std::nan(""), 1e9));
  DecodedCommand unknown;
  unknown.values.push_back({static_cast<TxQuantity>(kTxQuantityCount), 0.0, 1e9});
  EXPECT_FALSE(matches(unknown, a, limits));
  EXPECT_TRUE(std::isnan(tx_expected(static_cast<TxQuantity>(kTxQuantityCount), a, limits)));
}

TEST(TxDecode, WhatEachQuantityMustBe) {
  Limits l;
  l.propulsion_min_mps2 = -1.0;
  l.steer_rate_table = {{0.0, 0.6}, {5.0, 0.9}, {15.0, 0.15}};
  Actuation a;
  a.enable = true;
  a.steer_angle_rad = -0.125;
  a.steer_torque = 42;
  a.accel_mps2 = -2.5;
  a.brake_decel_mps2 = 0.5;
  a.gear = Gear::kReverse;
  EXPECT_EQ(tx_expected(TxQuantity::kEnable, a, l), 1.0);
  EXPECT_EQ(tx_expected(TxQuantity::kSteerAngle, a, l), -0.125);
  EXPECT_EQ(tx_expected(TxQuantity::kSteerTorque, a, l), 42.0);
  EXPECT_EQ(tx_expected(TxQuantity::kAccel, a, l), -2.5);
  EXPECT_EQ(tx_expected(TxQuantity::kPropulsion, a, l), -1.0);  // regen serves down to -1
  EXPECT_EQ(tx_expected(TxQuantity::kBrakeDecel, a, l), 1.5);   // the friction brake the rest
  EXPECT_EQ(tx_expected(TxQuantity::kBrakeState, a, l), 1.0);   // braking
  EXPECT_EQ(tx_expected(TxQuantity::kBrakeHold, a, l), 0.0);
  EXPECT_EQ(tx_expected(TxQuantity::kGear, a, l), 2.0);            // reverse
  EXPECT_EQ(tx_expected(TxQuantity::kSteerRateLimit, a, l), 0.9);  // the fastest entry
  a.brake_decel_mps2 = 2.0;  // an explicit demand above the share wins
  EXPECT_EQ(tx_expected(TxQuantity::kBrakeDecel, a, l), 2.0);
  a.accel_mps2 = 0.5;
  a.brake_decel_mps2 = 0.0;
  EXPECT_EQ(tx_expected(TxQuantity::kPropulsion, a, l), 0.5);
  EXPECT_EQ(tx_expected(TxQuantity::kBrakeDecel, a, l), 0.0);
  EXPECT_EQ(tx_expected(TxQuantity::kBrakeState, a, l), 0.0);  // released
  a.brake_hold = true;
  EXPECT_EQ(tx_expected(TxQuantity::kBrakeHold, a, l), 1.0);
  EXPECT_EQ(tx_expected(TxQuantity::kBrakeState, a, l), 2.0);  // holding
  a.enable = false;  // nothing actuated: no torque, brake released, whatever else says
  EXPECT_EQ(tx_expected(TxQuantity::kEnable, a, l), 0.0);
  EXPECT_EQ(tx_expected(TxQuantity::kSteerTorque, a, l), 0.0);
  EXPECT_EQ(tx_expected(TxQuantity::kBrakeState, a, l), 0.0);
}

}  // namespace
}  // namespace zeus::safety::test
