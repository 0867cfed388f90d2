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

TEST(TxWhitelist, NoEncoderNoFrames) {
  Rig rig;
  rig.config.encoder = nullptr;
  rig.to_engaged();
  EXPECT_TRUE(rig.out.frames.empty());
  EXPECT_EQ(rig.mode(), Mode::kEngaged);
}

}  // namespace
}  // namespace zeus::safety::test
