// TX whitelist inside step(): a frame off the list is dropped and FAULTs at once; the step is
// re-encoded disabled so nothing of the offending actuation leaves.
#include <gtest/gtest.h>

#include "rig.hpp"

namespace zeus::safety::test {
namespace {

TEST(TxWhitelist, OnlyWhitelistedFramesLeave) {
  Rig rig;
  rig.to_engaged();
  ASSERT_EQ(rig.out.frames.size(), 2u);
  for (const dbc::CanFrame& f : rig.out.frames) {
    EXPECT_TRUE(f.id == kSteerCmdId || f.id == kLongCmdId);
  }
  const auto decoded = decode(rig.out);
  ASSERT_TRUE(decoded.has_value());
  EXPECT_TRUE(decoded->steer_enable);
  EXPECT_EQ(decoded->cycle, rig.state.cycle - 1);
  EXPECT_EQ(rig.state.counters.tx_frames, 2u * rig.state.counters.steps);
}

TEST(TxWhitelist, AFrameOffTheListFaultsAndIsDropped) {
  Rig rig;
  rig.encoder.extra_frame_id = 0x123;
  rig.encoder.bad_only_when_enabled = true;
  rig.to_armed();
  EXPECT_EQ(rig.mode(), Mode::kArmed);  // disabled frames are fine
  rig.tick(rig.current(), {Request::kEngage});
  EXPECT_EQ(rig.mode(), Mode::kFault);
  EXPECT_TRUE(rig.state.latched.has(Fault::kTxNotWhitelisted));
  EXPECT_FALSE(rig.out.actuation.enable);
  ASSERT_EQ(rig.out.frames.size(), 2u);  // the re-encoded, disabled pair only
  const auto decoded = decode(rig.out);
  ASSERT_TRUE(decoded.has_value());
  EXPECT_FALSE(decoded->steer_enable);
  EXPECT_FALSE(decoded->long_enable);
  for (const dbc::CanFrame& f : rig.out.frames) EXPECT_NE(f.id, 0x123u);
  EXPECT_EQ(rig.state.counters.tx_dropped, 1u);
}

TEST(TxWhitelist, WrongLengthExtendedErrorAndRemoteFramesAreOffTheList) {
  struct BadEncoder final : CommandEncoder {
    int kind = 0;
    void encode(const Actuation&, const TxTick&, FrameSink& sink) const override {
      dbc::CanFrame f;
      f.id = kSteerCmdId;
      f.len = kind == 0 ? 7 : 8;
      f.extended = kind == 1;
      f.error = kind == 2;
      f.remote = kind == 3;
      sink.send(f);
    }
  };
  for (int kind = 0; kind < 4; ++kind) {
    BadEncoder encoder;
    encoder.kind = kind;
    Config config = make_config(&encoder);
    const StepResult r = step(config, State{}, Inputs{}, kSecond);
    EXPECT_TRUE(r.outputs.faults.has(Fault::kTxNotWhitelisted)) << kind;
    EXPECT_TRUE(r.outputs.frames.empty()) << kind;
    EXPECT_EQ(r.state.mode, Mode::kFault);
  }
}

TEST(TxWhitelist, TooManyFramesOverflowAndFault) {
  Rig rig;
  rig.encoder.extra_frames = static_cast<int>(kMaxTxFramesPerStep);
  rig.tick();
  EXPECT_TRUE(rig.out.faults.has(Fault::kTxOverflow));
  EXPECT_EQ(rig.out.frames.size(), kMaxTxFramesPerStep);
  EXPECT_TRUE(rig.out.frames.full());
  EXPECT_EQ(rig.mode(), Mode::kFault);
  EXPECT_GT(rig.state.counters.tx_dropped, 0u);
}

// The profile's allowed transmit rate (TxMessage::min_interval_ns), checked in the core.
Rig rate_rig(TimeNs steer_min_interval) {
  Rig rig;
  rig.config.tx_whitelist[0].min_interval_ns = steer_min_interval;
  return rig;
}

bool has_id(const Outputs& out, std::uint32_t id) {
  for (const dbc::CanFrame& f : out.frames) {
    if (f.id == id) return true;
  }
  return false;
}

TEST(TxRate, FramesAtTheAllowedIntervalLeave) {
  Rig rig = rate_rig(kPeriod);
  rig.to_engaged();
  for (int i = 0; i < 20; ++i) rig.tick(rig.current());
  EXPECT_EQ(rig.mode(), Mode::kEngaged);
  EXPECT_EQ(rig.out.frames.size(), 2u);
  EXPECT_EQ(rig.state.tx[0].last_ns, rig.now_ns);
  EXPECT_TRUE(rig.state.tx[1].sent);
}

// Steps closer than a frame's cycle would send it faster (200 Hz against a 10 ms cycle). A step
// sooner than the interval faults, and its re-encoded disabled frame of that id is dropped as well:
// nothing of that id leaves sooner than allowed, not even the disabling frame.
TEST(TxRate, AFrameSoonerThanTheIntervalIsDroppedAndFaults) {
  Rig rig = rate_rig(kPeriod);
  rig.to_engaged();
  const TimeNs last_steer = rig.now_ns;
  const std::uint64_t dropped = rig.state.counters.tx_dropped;
  rig.tick(rig.command(0, 0, 0, Gear::kNone, kPeriod / 2), {}, kPeriod / 2);
  EXPECT_TRUE(rig.out.faults.has(Fault::kTxRate));
  EXPECT_EQ(rig.mode(), Mode::kFault);
  EXPECT_FALSE(rig.out.actuation.enable);
  EXPECT_FALSE(has_id(rig.out, kSteerCmdId));  // neither the enabled nor the disabled one
  ASSERT_TRUE(has_id(rig.out, kLongCmdId));    // not rate-limited: the disabled frame leaves
  EXPECT_EQ(rig.out.frames.size(), 1u);
  EXPECT_EQ(rig.out.frames[0].data[0] & 1, 0);  // disabled
  EXPECT_EQ(rig.state.tx[0].last_ns, last_steer);
  EXPECT_EQ(rig.state.counters.tx_dropped, dropped + 2);
  rig.tick({}, {}, kPeriod / 2);  // a full interval after the last one: the disabled frame
  EXPECT_TRUE(has_id(rig.out, kSteerCmdId));
  EXPECT_FALSE(rig.out.faults.has(Fault::kTxRate));
}

TEST(TxRate, TwoFramesOfOneIdInOneStepFault) {
  Rig rig = rate_rig(kPeriod);
  rig.encoder.extra_frames = 1;  // a second steering frame
  rig.tick();
  EXPECT_TRUE(rig.out.faults.has(Fault::kTxRate));
  EXPECT_EQ(rig.mode(), Mode::kFault);
  EXPECT_EQ(rig.out.frames.size(), 2u);  // one of each id
}

// The re-encode after a violation replaces the first encoding's frames, and their times: the
// disabled frame of an id the first encoding already sent is not "too soon" after itself.
TEST(TxRate, TheDisabledReencodeIsCheckedAgainstThePreviousStep) {
  Rig rig = rate_rig(kPeriod);
  rig.config.tx_whitelist[1].min_interval_ns = kPeriod;
  rig.encoder.extra_frame_id = 0x123;
  rig.encoder.bad_only_when_enabled = true;
  rig.to_armed();
  rig.tick(rig.current(), {Request::kEngage});
  EXPECT_TRUE(rig.out.faults.has(Fault::kTxNotWhitelisted));
  EXPECT_FALSE(rig.out.faults.has(Fault::kTxRate));
  EXPECT_EQ(rig.out.frames.size(), 2u);
  EXPECT_EQ(rig.state.tx[0].last_ns, rig.now_ns);
}

TEST(TxRate, AClockGoingBackwardsSendsNothingRateLimited) {
  Rig rig = rate_rig(kPeriod);
  rig.tick();
  rig.tick({}, {}, -kPeriod);
  EXPECT_TRUE(rig.state.latched.has(Fault::kClockBackwards));
  EXPECT_FALSE(has_id(rig.out, kSteerCmdId));
}

TEST(TxWhitelist, NoEncoderNoFrames) {
  Rig rig;
  rig.config.encoder = nullptr;
  rig.to_engaged();
  EXPECT_TRUE(rig.out.frames.empty());
  EXPECT_EQ(rig.mode(), Mode::kEngaged);
}

}  // namespace
}  // namespace zeus::safety::test
