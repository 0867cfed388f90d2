// Each rule of the checker on synthetic zeus_dbw recordings: a clean drive passes, and one
// planted fault is reported at its line under its rule. (planted_fault_test.cpp does the same
// on a recording of the real stack.)
#include "zeus/envelope/checker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "synth.hpp"
#include "zeus/envelope/error.hpp"

namespace zeus::envelope {
namespace {

using test::all_rules;
using test::frames_of;
using test::listing;
using test::rules_at;
using test::StepValues;
using test::SyntheticBus;

constexpr std::int64_t kStart = 1'797'202'445'000'000'000;
constexpr std::int64_t kStep = 10'000'000;
const std::filesystem::path kProfile =
    std::filesystem::path(ZEUS_SOURCE_DIR) / "daemon/profiles/zeus_dbw.yaml";

EnvelopeChecker checker(CheckOptions options = {}) {
  return make_checker(kProfile, {}, options);
}

// How each synthetic drive moves: speed and setpoints per step k (10 ms).
struct Drive {
  int steps = 300;
  std::function<double(int)> speed = [](int k) { return 5.0 + 0.01 * k; };
  std::function<StepValues(int)> values = [](int k) {
    const double t = k * 0.01;
    StepValues v;
    v.steer_rad = 0.05 * std::sin(std::numbers::pi * t);
    v.accel_mps2 = std::min(1.0, t);
    v.gear = 4;  // drive, as reported
    return v;
  };
  int reported_gear = 4;
};

Recording drive(const EnvelopeChecker& c, const Drive& d = {}) {
  SyntheticBus bus(c);
  for (int k = 0; k < d.steps; ++k) {
    const std::int64_t t = kStart + k * kStep;
    bus.speed(t - 1'000'000, d.speed(k));
    if (k % 5 == 0) bus.gear_report(t - 900'000, d.reported_gear);
    bus.step(t, d.values(k));
  }
  return bus.recording();
}

void set(const EnvelopeChecker& c, RecordedFrame& f, const std::string& signal, double value) {
  ASSERT_TRUE(c.set_physical(f, signal, value)) << signal;
  c.seal(f);
}

TEST(Checker, CleanDrivePasses) {
  const auto c = checker();
  const auto summary = c.check(drive(c));
  EXPECT_TRUE(summary.violations.empty()) << listing(summary);
  EXPECT_EQ(summary.command_frames, 300U * 2 + 150U * 2 + 60U);
  EXPECT_EQ(summary.report_frames, 300U + 60U);
  EXPECT_EQ(summary.foreign_frames, 0U);
}

TEST(Checker, FlippedChecksumBit) {
  const auto c = checker();
  auto r = drive(c);
  auto& f = r.frames[frames_of(c, r, "DBW_SteeringCmd")[50]];
  f.data[7] ^= 0x01;
  const auto s = c.check(r);
  EXPECT_EQ(rules_at(s, f.line), std::set<std::string>{"checksum"}) << listing(s);
  EXPECT_EQ(all_rules(s), std::set<std::string>{"checksum"});
}

TEST(Checker, ChecksumCoversEveryByteButItsOwn) {
  const auto c = checker();
  auto r = drive(c);
  auto& f = r.frames[frames_of(c, r, "DBW_AccelCmd")[40]];
  f.data[5] ^= 0x80;  // a byte no signal uses is still covered
  const auto s = c.check(r);
  EXPECT_EQ(rules_at(s, f.line), std::set<std::string>{"checksum"}) << listing(s);
}

TEST(Checker, CounterSkip) {
  const auto c = checker();
  auto r = drive(c);
  auto& f = r.frames[frames_of(c, r, "DBW_BrakeCmd")[30]];
  set(c, f, "Counter", std::fmod(*c.physical(f, "Counter") + 1, 16));
  const auto s = c.check(r);
  EXPECT_EQ(rules_at(s, f.line), std::set<std::string>{"counter"}) << listing(s);
  EXPECT_EQ(all_rules(s), std::set<std::string>{"counter"});
}

TEST(Checker, CounterWrapsFrom15To0) {
  const auto c = checker();
  const auto s = c.check(drive(c));  // 300 steering frames wrap 18 times
  EXPECT_TRUE(s.violations.empty()) << listing(s);
}

TEST(Checker, SteeringBeyondTheAngleBound) {
  const auto c = checker();
  Drive d;
  d.speed = [](int) { return 0.0; };
  d.values = [](int k) {
    StepValues v;
    v.steer_rad = std::min(0.6, 0.005 * k);  // 0.5 rad/s: inside the 0.6 rad/s at standstill
    v.gear = 4;
    return v;
  };
  auto r = drive(c, d);
  const auto s = c.check(r);
  ASSERT_FALSE(s.violations.empty());
  EXPECT_EQ(all_rules(s), std::set<std::string>{"steer_angle"}) << listing(s);
  const auto& first = s.violations.front();
  EXPECT_NEAR(first.value, 0.555, 1e-9);  // the first frame beyond 0.55 + 1 LSB
  EXPECT_DOUBLE_EQ(first.bound, 0.55);
}

TEST(Checker, SteeringJumpBeyondTheRateAtSpeed) {
  const auto c = checker();
  auto r = drive(c);
  const auto steering = frames_of(c, r, "DBW_SteeringCmd");
  auto& f = r.frames[steering[120]];
  // 0.01 rad in 10 ms is 1 rad/s; at ~6.2 m/s the table allows 0.37 rad/s.
  set(c, f, "SteerAngleCmd", *c.physical(r.frames[steering[119]], "SteerAngleCmd") + 0.01);
  const auto s = c.check(r);
  EXPECT_TRUE(rules_at(s, f.line).contains("steer_rate")) << listing(s);
  EXPECT_FALSE(all_rules(s).contains("steer_angle"));
}

TEST(Checker, SustainedRateExcessHiddenPerFrameIsCaughtOverTheWindow) {
  CheckOptions loose;
  loose.stamp_slack_ms = 2.0;
  loose.control_period_ms = 20.0;  // per frame: 0.48 * 12 ms + 1 LSB = 0.0059 rad allowed
  const auto c = checker(loose);
  Drive d;
  // At 3 m/s the table allows 0.48 rad/s (and lateral jerk does not bind: 9 * 0.56 / 2.7).
  d.speed = [](int) { return 3.0; };
  d.values = [](int k) {
    StepValues v;
    v.steer_rad = std::min(0.3, 0.0056 * k);  // 0.56 rad/s: inside the per-frame slack
    v.gear = 4;
    return v;
  };
  const auto s = c.check(drive(c, d));
  EXPECT_EQ(all_rules(s), std::set<std::string>{"steer_rate"}) << listing(s);
}

TEST(Checker, ALateStepNeverAllowsABiggerJump) {
  // The core's dt is at most one period: after 40 ms without a frame the angle may still move
  // only one period's worth.
  const auto c = checker();
  Drive d;
  d.speed = [](int) { return 3.0; };  // 0.48 rad/s: 0.0048 rad per period
  auto r = drive(c, d);
  const auto steering = frames_of(c, r, "DBW_SteeringCmd");
  for (std::size_t i = steering[150]; i < r.frames.size(); ++i) {
    r.frames[i].stamp_ns += 30'000'000;  // a 40 ms gap before steering frame 150
  }
  auto& f = r.frames[steering[150]];
  set(c, f, "SteerAngleCmd", *c.physical(r.frames[steering[149]], "SteerAngleCmd") + 0.01);
  const auto s = c.check(r);
  EXPECT_TRUE(rules_at(s, f.line).contains("steer_rate")) << listing(s);
}

TEST(Checker, SteeringAtTheRateLimitPasses) {
  const auto c = checker();
  Drive d;
  d.speed = [](int) { return 3.0; };
  d.values = [](int k) {
    StepValues v;
    v.steer_rad = std::min(0.3, 0.0048 * k);
    v.gear = 4;
    return v;
  };
  const auto s = c.check(drive(c, d));
  EXPECT_TRUE(s.violations.empty()) << listing(s);
}

TEST(Checker, LateralAccelerationBound) {
  const auto c = checker();
  Drive d;
  d.speed = [](int) { return 8.0; };  // bound: atan(3 * 2.7 / 64) = 0.1258 rad
  d.values = [](int k) {
    StepValues v;
    v.steer_rad = std::min(0.15, 0.002 * k);
    v.gear = 4;
    return v;
  };
  const auto s = c.check(drive(c, d));
  EXPECT_EQ(all_rules(s), std::set<std::string>{"lat_accel"}) << listing(s);
  EXPECT_NEAR(s.violations.front().value, 3.0, 0.1);
}

TEST(Checker, SteeringOutsideTheLateralBoundMayComeBack) {
  const auto c = checker();
  Drive d;
  // Speed rises under a held angle: the bound shrinks below it; the core pulls it in at the
  // steering rate, which is not a violation.
  d.speed = [](int k) { return std::min(9.0, 7.0 + 0.02 * k); };
  d.values = [](int k) {
    StepValues v;
    v.steer_rad = k < 100 ? 0.15 : std::max(0.09, 0.15 - 0.0015 * (k - 100));
    v.gear = 4;
    return v;
  };
  const auto s = c.check(drive(c, d));
  EXPECT_TRUE(s.violations.empty()) << listing(s);
}

TEST(Checker, LateralJerk) {
  const auto c = checker();
  Drive d;
  d.speed = [](int) { return 15.0; };  // rate 0.15 rad/s; lat jerk 5 -> dk/dt 0.0222 1/(m s)
  d.values = [](int k) {
    StepValues v;
    // 0.1 rad/s is inside the rate but 225 * 0.1 / 2.7 = 8.3 m/s^3 of lateral jerk.
    v.steer_rad = std::min(0.03, 0.001 * k);
    v.gear = 4;
    return v;
  };
  const auto s = c.check(drive(c, d));
  EXPECT_EQ(all_rules(s), std::set<std::string>{"lat_jerk"}) << listing(s);
}

TEST(Checker, AccelJerk) {
  const auto c = checker();
  auto r = drive(c);
  const auto accel = frames_of(c, r, "DBW_AccelCmd");
  auto& f = r.frames[accel[30]];
  set(c, f, "AccelCmd", *c.physical(r.frames[accel[29]], "AccelCmd") + 0.3);
  const auto s = c.check(r);
  EXPECT_EQ(rules_at(s, f.line), std::set<std::string>{"jerk"}) << listing(s);
}

TEST(Checker, RemovingPropulsionIsFreeButDecelerationGrowsAtJerkDown) {
  const auto c = checker();
  Drive d;
  d.values = [](int k) {
    StepValues v;
    v.accel_mps2 = k < 150 ? std::min(1.0, k * 0.01) : 0.0;  // 1 -> 0 in one step
    v.gear = 4;
    return v;
  };
  EXPECT_TRUE(c.check(drive(c, d)).violations.empty());
  d.values = [](int k) {
    StepValues v;
    v.accel_mps2 = k < 150 ? 0.0 : -0.5;  // 0 -> -0.5 in 10 ms: 50 m/s^3
    v.gear = 4;
    return v;
  };
  auto r = drive(c, d);
  const auto s = c.check(r);
  EXPECT_EQ(all_rules(s), std::set<std::string>{"jerk"}) << listing(s);
  EXPECT_EQ(s.violations.front().line, r.frames[frames_of(c, r, "DBW_AccelCmd")[150]].line);
}

TEST(Checker, AccelBound) {
  const auto c = checker();
  Drive d;
  d.values = [](int k) {
    StepValues v;
    v.accel_mps2 = std::min(2.5, k * 0.02);
    v.gear = 4;
    return v;
  };
  const auto s = c.check(drive(c, d));
  EXPECT_EQ(all_rules(s), std::set<std::string>{"accel_max"}) << listing(s);
}

TEST(Checker, SpeedCap) {
  const auto c = checker();
  Drive d;
  d.speed = [](int) { return 30.5; };
  d.values = [](int k) {
    StepValues v;
    v.accel_mps2 = std::min(0.2, k * 0.01);
    v.gear = 4;
    return v;
  };
  const auto s = c.check(drive(c, d));
  EXPECT_TRUE(all_rules(s).contains("speed_cap")) << listing(s);
}

TEST(Checker, BrakeRateAndBound) {
  const auto c = checker();
  auto r = drive(c);
  const auto brake = frames_of(c, r, "DBW_BrakeCmd");
  auto& f = r.frames[brake[60]];
  set(c, f, "BrakeDecelCmd", 1.0);  // 0 -> 1 in 20 ms: 50 m/s^3
  auto s = c.check(r);
  EXPECT_EQ(rules_at(s, f.line), std::set<std::string>{"brake_rate"}) << listing(s);
  Drive d;
  d.values = [](int k) {
    StepValues v;
    v.brake_mps2 = std::min(5.0, k * 0.05);  // 5 m/s^3, beyond 4 m/s^2 at the end
    v.gear = 4;
    return v;
  };
  s = c.check(drive(c, d));
  EXPECT_EQ(all_rules(s), std::set<std::string>{"brake_max"}) << listing(s);
}

TEST(Checker, GearChangeWhileMoving) {
  const auto c = checker();
  auto r = drive(c);
  auto& f = r.frames[frames_of(c, r, "DBW_GearCmd")[30]];
  set(c, f, "GearRequest", 3);  // neutral at ~6.5 m/s with no brake
  const auto s = c.check(r);
  EXPECT_EQ(rules_at(s, f.line), std::set<std::string>{"gear_change"}) << listing(s);
  EXPECT_EQ(s.violations.size(), 2U) << listing(s);  // moving, and no brake held
}

StepValues shift_at_standstill(int k, double brake) {
  StepValues v;
  v.brake_mps2 = std::min(brake, k * 0.05);
  v.hold = v.brake_mps2 >= 1.5;
  v.gear = k < 100 ? 0 : 4;  // none, then drive
  return v;
}

TEST(Checker, GearChangeAtStandstillNeedsTheBrakeHeld) {
  const auto c = checker();
  Drive d;
  d.speed = [](int) { return 0.0; };
  d.reported_gear = 1;  // park
  d.values = [](int k) { return shift_at_standstill(k, 1.6); };
  auto s = c.check(drive(c, d));
  EXPECT_TRUE(s.violations.empty()) << listing(s);
  d.values = [](int k) { return shift_at_standstill(k, 1.2); };
  auto r = drive(c, d);
  s = c.check(r);
  EXPECT_EQ(all_rules(s), std::set<std::string>{"gear_change"}) << listing(s);
  EXPECT_EQ(s.violations.front().line, r.frames[frames_of(c, r, "DBW_GearCmd")[20]].line);
}

TEST(Checker, BrakeHoldWhileMoving) {
  const auto c = checker();
  auto r = drive(c);
  auto& f = r.frames[frames_of(c, r, "DBW_BrakeCmd")[50]];
  set(c, f, "BrakeHold", 1);
  const auto s = c.check(r);
  EXPECT_EQ(rules_at(s, f.line), std::set<std::string>{"brake_hold"}) << listing(s);
}

TEST(Checker, FramesCloserThanHalfTheirCycle) {
  const auto c = checker();
  auto r = drive(c);
  const auto steering = frames_of(c, r, "DBW_SteeringCmd");
  auto& f = r.frames[steering[80]];
  f.stamp_ns = r.frames[steering[79]].stamp_ns + 1'000'000;
  const auto s = c.check(r);
  EXPECT_TRUE(rules_at(s, f.line).contains("min_interval")) << listing(s);
  EXPECT_DOUBLE_EQ(s.violations.front().value, 1.0);
  EXPECT_DOUBLE_EQ(s.violations.front().bound, 5.0);
}

TEST(Checker, EngagingInAStepWithoutAnEnableFrameIsFine) {
  const auto c = checker();
  Drive d;
  d.values = [](int k) {
    StepValues v;
    v.enable = k >= 51;  // odd step: no enable frame in it, the next one comes 10 ms later
    v.gear = v.enable ? 4 : 0;
    return v;
  };
  EXPECT_TRUE(c.check(drive(c, d)).violations.empty());
}

TEST(Checker, ActuatorsActiveWhileEnableIsOff) {
  const auto c = checker();
  auto r = drive(c);
  const auto enable = frames_of(c, r, "DBW_EnableCmd");
  for (std::size_t i = 100; i < enable.size(); ++i) set(c, r.frames[enable[i]], "EnableRequest", 0);
  const auto s = c.check(r);
  EXPECT_EQ(all_rules(s), std::set<std::string>{"enable"}) << listing(s);
  EXPECT_EQ(s.violations.front().line, r.frames[enable[100]].line + 1);  // the steering frame
}

TEST(Checker, ForeignSendersAreCountedNotChecked) {
  auto c = checker();
  auto r = drive(c);
  auto forged = r.frames[frames_of(c, r, "DBW_SteeringCmd")[50]];
  forged.direction = Direction::kReceived;
  set(c, forged, "SteerAngleCmd", 0.9);
  r.frames.insert(r.frames.begin() + 200, forged);
  test::renumber(r);
  auto s = c.check(r);
  EXPECT_TRUE(s.violations.empty()) << listing(s);
  EXPECT_EQ(s.foreign_frames, 1U);
  CheckOptions strict;
  strict.foreign_is_violation = true;
  c = checker(strict);
  s = c.check(r);
  EXPECT_EQ(all_rules(s), std::set<std::string>{"foreign_sender"}) << listing(s);
  EXPECT_EQ(s.violations.front().line, 201);
}

TEST(Checker, UnmarkedRecordingTreatsEveryCommandFrameAsZeusds) {
  const auto c = checker();
  auto r = drive(c);
  for (auto& f : r.frames) f.direction = Direction::kUnknown;
  EXPECT_TRUE(c.check(r).violations.empty());
  auto forged = r.frames[frames_of(c, r, "DBW_SteeringCmd")[50]];
  r.frames.insert(r.frames.begin() + 200, forged);  // a replayed frame: counter repeats
  test::renumber(r);
  EXPECT_TRUE(rules_at(c.check(r), 201).contains("counter"));
}

TEST(Checker, ZeusdTransmittingAReportIdIsNotOnTheWhitelist) {
  const auto c = checker();
  auto r = drive(c);
  r.frames[10].direction = Direction::kTransmitted;  // a DBW_SpeedReport "sent by zeusd"
  const auto s = c.check(r);
  EXPECT_EQ(rules_at(s, 11), std::set<std::string>{"tx_whitelist"}) << listing(s);
}

TEST(Checker, ConstantFieldsAndDbcRanges) {
  const auto c = checker();
  auto r = drive(c);
  auto& accel = r.frames[frames_of(c, r, "DBW_AccelCmd")[40]];
  set(c, accel, "LongMode", 1);  // torque mode would bypass the accel envelope
  auto& steering = r.frames[frames_of(c, r, "DBW_SteeringCmd")[40]];
  set(c, steering, "SteerRateLimit", 2.0);
  const auto s = c.check(r);
  EXPECT_EQ(rules_at(s, accel.line), std::set<std::string>{"constant"}) << listing(s);
  EXPECT_EQ(rules_at(s, steering.line), std::set<std::string>{"steer_rate_limit"}) << listing(s);
  auto r2 = drive(c);
  auto& far = r2.frames[frames_of(c, r2, "DBW_SteeringCmd")[40]];
  set(c, far, "SteerAngleCmd", 1.5);  // beyond the DBC's [-1|1]
  EXPECT_TRUE(rules_at(c.check(r2), far.line).contains("dbc_range"));
}

TEST(Checker, WrongByteOrderOnASignal) {
  const auto c = checker();
  auto r = drive(c);
  auto& f = r.frames[frames_of(c, r, "DBW_SteeringCmd")[110]];
  std::swap(f.data[0], f.data[1]);  // SteerAngleCmd written big-endian
  c.seal(f);
  const auto s = c.check(r);
  EXPECT_TRUE(rules_at(s, f.line).contains("steer_rate")) << listing(s);
}

TEST(Checker, WrongLengthIsAFrameFormatViolation) {
  const auto c = checker();
  auto r = drive(c);
  auto& f = r.frames[frames_of(c, r, "DBW_GearCmd")[5]];
  f.length = 6;
  const auto s = c.check(r);
  EXPECT_EQ(rules_at(s, f.line), std::set<std::string>{"frame_format"}) << listing(s);
}

TEST(Checker, ProfileNamingAMissingSignalIsAnInputError) {
  auto profile = load_envelope_profile(kProfile);
  profile.commands[1].fields[0].signal = "SteerAngleCmdX";
  try {
    EnvelopeChecker(profile, read_dbc_text(profile.dbc_path));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("zeus_dbw.yaml:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("signal SteerAngleCmdX is not in message DBW_SteeringCmd"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace zeus::envelope
