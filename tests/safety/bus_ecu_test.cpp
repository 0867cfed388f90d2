// The bus and the ECU, cross-checked: a foreign sender of our own ids, the CAN controller's
// state, and the ECU's reported enable against the one we request.
#include <gtest/gtest.h>

#include "rig.hpp"

namespace zeus::safety::test {
namespace {

TEST(ForeignSender, AFrameWithOurIdFaultsAtOnceInEveryMode) {
  for (const Mode mode : {Mode::kStandby, Mode::kArmed, Mode::kEngaged, Mode::kSafeStop}) {
    SCOPED_TRACE(to_string(mode));
    Rig rig;
    if (mode == Mode::kArmed) rig.to_armed();
    if (mode == Mode::kEngaged) rig.to_engaged();
    if (mode == Mode::kSafeStop) rig.to_safe_stop();
    ASSERT_EQ(rig.mode(), mode);
    rig.inputs.foreign_frames = 3;
    rig.inputs.foreign_id = kSteerCmdId;
    rig.tick(rig.current());
    EXPECT_EQ(rig.mode(), Mode::kFault);
    EXPECT_TRUE(rig.out.faults.has(Fault::kForeignSender));
    EXPECT_TRUE(rig.state.latched.has(Fault::kForeignSender));
    EXPECT_FALSE(rig.out.actuation.enable);
    EXPECT_EQ(rig.out.foreign_frames, 3u);
    EXPECT_EQ(rig.state.foreign_id, kSteerCmdId);
    EXPECT_EQ(rig.state.counters.foreign_frames, 3u);
  }
}

TEST(ForeignSender, TheFirstIdStaysUntilAReset) {
  Rig rig;
  rig.inputs.foreign_frames = 1;
  rig.inputs.foreign_id = kLongCmdId;
  rig.tick();
  rig.inputs.foreign_id = kSteerCmdId;
  rig.tick();
  EXPECT_EQ(rig.state.foreign_id, kLongCmdId);
  // While it keeps sending, a reset is refused; once it stopped, the reset clears it.
  rig.tick(std::nullopt, {Request::kReset});
  EXPECT_FALSE(rig.reply().accepted);
  rig.inputs.foreign_frames = 0;
  rig.tick(std::nullopt, {Request::kReset});
  EXPECT_TRUE(rig.reply().accepted);
  EXPECT_EQ(rig.state.foreign_id, std::nullopt);
  EXPECT_EQ(rig.out.foreign_frames, 0u);
  EXPECT_EQ(rig.state.counters.foreign_frames, 3u);
}

TEST(BusHealth, PassiveOrBusOffFaultsAWarningIsOnlyReported) {
  Rig warning;
  warning.to_engaged();
  warning.inputs.bus_health = BusHealth::kWarning;
  warning.tick(warning.current());
  EXPECT_EQ(warning.mode(), Mode::kEngaged);
  EXPECT_EQ(warning.out.bus_health, BusHealth::kWarning);
  EXPECT_FALSE(warning.out.faults.any());
  for (const BusHealth h : {BusHealth::kPassive, BusHealth::kBusOff, static_cast<BusHealth>(9)}) {
    Rig rig;
    rig.to_engaged();
    rig.inputs.bus_health = h;
    rig.tick(rig.current());
    EXPECT_EQ(rig.mode(), Mode::kFault) << to_string(h);
    EXPECT_TRUE(rig.state.latched.has(Fault::kBusError));
    EXPECT_EQ(rig.out.bus_health, h);
  }
}

// Injected enable frames can enable the ECU while zeusd is in STANDBY: the core must notice.
TEST(EcuEnable, EnabledWhileWeDoNotRequestItFaultsAfterTheGrace) {
  Rig rig;
  rig.ecu_follows_enable = false;
  rig.report.dbw_enabled = true;
  const TimeNs grace = rig.config.limits.ecu_enable_grace_ns;
  rig.tick();
  const TimeNs since = rig.now_ns;
  while (rig.now_ns + kPeriod - since <= grace) {
    rig.tick();
    ASSERT_FALSE(rig.out.faults.has(Fault::kEcuEnableMismatch)) << rig.now_ns - since;
  }
  rig.tick();  // grace + 10 ms
  EXPECT_TRUE(rig.out.faults.has(Fault::kEcuEnableMismatch));
  EXPECT_EQ(rig.mode(), Mode::kFault);
}

TEST(EcuEnable, NotEnabledWhileWeRequestItFaultsAfterTheGrace) {
  Rig rig;
  rig.to_engaged();
  rig.ecu_follows_enable = false;
  rig.report.dbw_enabled = false;  // the ECU never follows
  for (int i = 0; i < 11; ++i) rig.tick(rig.current());
  EXPECT_EQ(rig.mode(), Mode::kEngaged);  // 100 ms of mismatch: still within the grace
  rig.tick(rig.current());
  EXPECT_EQ(rig.mode(), Mode::kFault);
  EXPECT_TRUE(rig.state.latched.has(Fault::kEcuEnableMismatch));
}

TEST(EcuEnable, AnEcuThatFollowsWithinTheGraceIsFine) {
  Rig rig;
  rig.ecu_follows_enable = false;
  rig.to_engaged();
  for (int i = 0; i < 8; ++i) rig.tick(rig.current());  // 80 ms to enable
  rig.report.dbw_enabled = true;
  for (int i = 0; i < 50; ++i) rig.tick(rig.current());
  rig.tick(rig.current(), {Request::kEstop});
  for (int i = 0; i < 400 && rig.mode() == Mode::kSafeStop; ++i) {
    if (rig.out.actuation.gear == Gear::kPark) rig.report.gear = Gear::kPark;
    rig.tick();
  }
  ASSERT_EQ(rig.mode(), Mode::kStandby);
  for (int i = 0; i < 8; ++i) rig.tick();  // 80 ms to disable
  rig.report.dbw_enabled = false;
  for (int i = 0; i < 50; ++i) rig.tick();
  EXPECT_FALSE(rig.state.latched.any());
  EXPECT_EQ(rig.mode(), Mode::kStandby);
}

}  // namespace
}  // namespace zeus::safety::test
