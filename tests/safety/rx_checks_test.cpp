// Feedback RX checks: counter skip / repeat / out of range, bad checksum, lag at exactly
// feedback_lag_periods periods, unknown messages; each -> FAULT from any mode.
#include <gtest/gtest.h>

#include "rig.hpp"

namespace zeus::safety::test {
namespace {

// Rig whose steering report (message 0) is fed by hand, the others automatically.
struct ManualRig : Rig {
  ManualRig() {
    // The steering report moves to the end; the automatic feed covers only the first two.
    config.rx = {{"speed_report", kPeriod, 16, true},
                 {"status", 2 * kPeriod, 0, false},
                 {"steering_report", kPeriod, 16, true}};
    fed_messages = 2;
  }
};

Inputs inputs_with(std::span<const RxEvent> events) {
  Inputs in;
  in.rx_events = events;
  return in;
}

TEST(RxChecks, CounterMustIncrementByOneAndWrap) {
  Config config = make_config(nullptr);
  State state;
  TimeNs now = kSecond;
  for (std::uint32_t c : {14u, 15u, 0u, 1u}) {
    const RxEvent ev{0, now, c, true};
    const StepResult r = step(config, state, inputs_with({&ev, 1}), now);
    EXPECT_FALSE(r.outputs.faults.has(Fault::kRxCounter)) << c;
    state = r.state;
    now += kPeriod;
  }
  EXPECT_EQ(state.counters.rx_counter_errors, 0u);
}

TEST(RxChecks, CounterSkipRepeatAndOutOfRangeFault) {
  for (std::uint32_t bad : {3u /* skip */, 1u /* repeat */, 16u /* beyond the modulo */}) {
    Config config = make_config(nullptr);
    const RxEvent first{0, kSecond, 1, true};
    State state = step(config, State{}, inputs_with({&first, 1}), kSecond).state;
    const RxEvent second{0, kSecond + kPeriod, bad, true};
    const StepResult r = step(config, state, inputs_with({&second, 1}), kSecond + kPeriod);
    EXPECT_TRUE(r.outputs.faults.has(Fault::kRxCounter)) << bad;
    EXPECT_EQ(r.state.mode, Mode::kFault);
    EXPECT_EQ(r.state.counters.rx_counter_errors, 1u);
    // A bad-counter frame does not count as a sign of life.
    EXPECT_EQ(r.state.rx[0].last_ns, kSecond);
    // The counter resynchronises: the next increment from the bad value is fine.
    const RxEvent third{0, kSecond + 2 * kPeriod, (bad + 1) % 16, true};
    const StepResult after = step(config, r.state, inputs_with({&third, 1}), kSecond + 2 * kPeriod);
    EXPECT_FALSE(after.outputs.faults.has(Fault::kRxCounter)) << bad;
  }
}

TEST(RxChecks, BadChecksumFaultsAndIsNotASignOfLife) {
  Rig rig;
  rig.to_engaged();
  const TimeNs before = rig.state.rx[1].last_ns;
  rig.feedback_silent = true;
  rig.extra_events.push_back({1, rig.now_ns + kPeriod, 5, false});
  rig.tick(rig.current());
  EXPECT_TRUE(rig.out.faults.has(Fault::kRxChecksum));
  EXPECT_EQ(rig.mode(), Mode::kFault);
  EXPECT_FALSE(rig.out.actuation.enable);
  EXPECT_EQ(rig.state.rx[1].last_ns, before);
  EXPECT_EQ(rig.state.counters.rx_checksum_errors, 1u);
  EXPECT_EQ(rig.state.counters.faults, 1u);
}

TEST(RxChecks, MessagesWithoutCounterOrChecksumIgnoreThem) {
  Config config = make_config(nullptr);
  State state;
  for (int i = 0; i < 3; ++i) {
    const RxEvent ev{2, kSecond + i * kPeriod, 7, false};  // "status": no counter, no checksum
    const StepResult r = step(config, state, inputs_with({&ev, 1}), kSecond + i * kPeriod);
    EXPECT_FALSE(r.outputs.faults.any());
    state = r.state;
  }
}

TEST(RxChecks, LagExactlyAtTenPeriods) {
  for (TimeNs extra : {TimeNs{-1}, TimeNs{0}, TimeNs{1}}) {
    ManualRig rig;
    rig.extra_events.push_back({2, rig.now_ns + kPeriod, 0, true});
    rig.to_engaged();
    const TimeNs last = rig.state.rx[2].last_ns;
    // Keep commands fresh while the steering report goes silent.
    while (rig.now_ns + kPeriod < last + 10 * kPeriod + extra) rig.tick(rig.current());
    const TimeNs dt = last + 10 * kPeriod + extra - rig.now_ns;
    rig.tick(rig.command(0, 0, 0, Gear::kNone, dt), {}, dt);
    EXPECT_EQ(rig.now_ns - last, 10 * kPeriod + extra);
    EXPECT_EQ(rig.out.faults.has(Fault::kRxLag), extra > 0) << extra;
    EXPECT_EQ(rig.mode(), extra > 0 ? Mode::kFault : Mode::kEngaged) << extra;
  }
}

TEST(RxChecks, LagIsCountedOncePerOnset) {
  Rig rig;
  rig.tick();
  rig.feedback_silent = true;
  for (int i = 0; i < 15; ++i) rig.tick();
  EXPECT_EQ(rig.mode(), Mode::kFault);
  EXPECT_EQ(rig.state.counters.rx_lag_errors, 2u);  // the two 10 ms messages
  EXPECT_TRUE(rig.state.rx[0].lagging);
  EXPECT_FALSE(rig.state.rx[2].lagging);  // the 20 ms one has 200 ms
  for (int i = 0; i < 10; ++i) rig.tick();
  EXPECT_EQ(rig.state.counters.rx_lag_errors, 3u);
}

TEST(RxChecks, FutureStampCountsAsNow) {
  Config config = make_config(nullptr);
  const RxEvent ev{0, 5 * kSecond, 0, true};
  const StepResult r = step(config, State{}, inputs_with({&ev, 1}), kSecond);
  EXPECT_EQ(r.state.rx[0].last_ns, kSecond);
  EXPECT_FALSE(r.outputs.faults.any());
}

TEST(RxChecks, UnknownMessageFaults) {
  Config config = make_config(nullptr);
  const RxEvent ev{99, kSecond, 0, true};
  const StepResult r = step(config, State{}, inputs_with({&ev, 1}), kSecond);
  EXPECT_TRUE(r.outputs.faults.has(Fault::kRxUnknown));
  EXPECT_EQ(r.state.counters.rx_unknown, 1u);
  EXPECT_EQ(r.state.mode, Mode::kFault);
}

TEST(RxChecks, NeverSeenMessagesDoNotLagButBlockArming) {
  Config config = make_config(nullptr);
  State state;
  for (int i = 0; i < 50; ++i) {
    state = step(config, state, Inputs{}, kSecond + i * kPeriod).state;
  }
  EXPECT_EQ(state.mode, Mode::kStandby);
}

}  // namespace
}  // namespace zeus::safety::test
