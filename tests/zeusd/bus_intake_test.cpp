// zeusd's bus intake: receive stamps on the core's clock, foreign frames with our own TX ids,
// the worst controller state between two steps; and the core seeing a stall's old stamps.
#include "zeus/daemon/bus_intake.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "zeus/can/error_frame.hpp"
#include "zeus/safety/core.hpp"

namespace zeus::daemon {
namespace {

using safety::BusHealth;
using safety::kMillisecond;
using safety::kSecond;

constexpr std::int64_t kRealOffset = 1'700'000'000 * kSecond;  // realtime - monotonic

ClockPair at(std::int64_t mono_ns) {
  return {mono_ns, mono_ns + kRealOffset};
}

dbc::CanFrame frame(std::uint32_t id, std::int64_t real_stamp_ns, bool extended = false) {
  dbc::CanFrame f;
  f.id = id;
  f.extended = extended;
  f.len = 8;
  f.stamp_ns = real_stamp_ns;
  return f;
}

TEST(ReceiveStamp, RealtimeStampIsShiftedOntoTheMonotonicClock) {
  const ClockPair now = at(50 * kSecond);
  // Received 30 ms before the drain: 30 ms old on the monotonic clock too.
  EXPECT_EQ(receive_stamp_mono(now.real_ns - 30 * kMillisecond, now, 0),
            50 * kSecond - 30 * kMillisecond);
  EXPECT_EQ(receive_stamp_mono(0, now, 0), now.mono_ns);  // unknown: the drain time
}

TEST(ReceiveStamp, NeverInTheFutureNorBeforeThePreviousDrain) {
  const ClockPair now = at(50 * kSecond);
  const std::int64_t floor = 49 * kSecond;
  // Realtime stepped back after the frame was stamped: it would look newer than now.
  EXPECT_EQ(receive_stamp_mono(now.real_ns + kSecond, now, floor), now.mono_ns);
  // Realtime stepped forward: it would look older than the previous drain, which found the
  // queue empty, so it arrived after that.
  EXPECT_EQ(receive_stamp_mono(now.real_ns - 3600 * kSecond, now, floor), floor);
  // A floor after now (a caller's mistake) never moves a stamp into the future.
  EXPECT_EQ(receive_stamp_mono(now.real_ns - kSecond, now, now.mono_ns + kSecond), now.mono_ns);
}

TEST(BusIntake, FramesWithOurOwnTxIdsAreForeign) {
  const std::vector<safety::TxMessage> own = {
      {0x60, false, 8}, {0x61, false, 8}, {0x1ABCDE, true, 8}};
  BusIntake intake(own);
  intake.begin_drain(at(kSecond));
  intake.on_frame(frame(0x100, 0));       // a report: not ours
  intake.on_frame(frame(0x61, 0, true));  // extended 0x61 is another id
  dbc::CanFrame error = can::make_state_error_frame(can::BusState::kErrorPassive, 130, 0);
  error.id = 0x61;  // error class bits, not an id
  intake.on_frame(error);
  EXPECT_EQ(intake.foreign_frames(), 0U);
  intake.on_frame(frame(0x61, 0));
  intake.on_frame(frame(0x60, 0));
  intake.on_frame(frame(0x1ABCDE, 0, true));
  EXPECT_EQ(intake.foreign_frames(), 3U);
  EXPECT_EQ(intake.foreign_id(), 0x61U);  // the first one, for the report
  intake.end_step(can::BusState::kErrorActive);
  EXPECT_EQ(intake.foreign_frames(), 0U);
  EXPECT_EQ(intake.foreign_id(), 0U);
}

TEST(BusIntake, BusHealthIsTheWorstStateSinceTheLastStep) {
  BusIntake intake({});
  EXPECT_EQ(intake.bus_health(), BusHealth::kOk);
  // Bus-off and a restart between two steps: the step still hears of the bus-off.
  intake.on_bus_state(can::BusState::kErrorWarning);
  intake.on_bus_state(can::BusState::kBusOff);
  intake.on_bus_state(can::BusState::kErrorActive);
  EXPECT_EQ(intake.bus_health(), BusHealth::kBusOff);
  intake.end_step(can::BusState::kErrorPassive);  // still passive now
  EXPECT_EQ(intake.bus_health(), BusHealth::kPassive);
  intake.end_step(can::BusState::kErrorActive);
  EXPECT_EQ(intake.bus_health(), BusHealth::kOk);
  EXPECT_EQ(to_bus_health(can::BusState::kErrorWarning), BusHealth::kWarning);
  EXPECT_EQ(worse(BusHealth::kPassive, BusHealth::kWarning), BusHealth::kPassive);
}

// Stamped with the time zeusd drains the bus, frames that waited in the queue while zeusd
// stalled would look fresh, and the stall would hide a feedback gap. With receive
// stamps, the first step after the stall sees how old the newest feedback really is.
TEST(BusIntake, FeedbackQueuedDuringAStallIsSeenAsOld) {
  safety::Config config;
  config.rx = {{"report", 10 * kMillisecond, 16, false}};
  BusIntake intake({});
  safety::State state;
  std::int64_t mono = kSecond;
  std::uint32_t counter = 0;
  const auto step = [&](std::vector<safety::RxEvent> events) {
    safety::Inputs inputs;
    inputs.rx_events = events;
    const auto result = safety::step(config, state, inputs, mono);
    state = result.state;
    return result.outputs;
  };
  for (int i = 0; i < 20; ++i) {  // normal running: drained as they arrive
    mono += 10 * kMillisecond;
    intake.begin_drain(at(mono));
    const auto stamp = intake.on_frame(frame(0x100, at(mono).real_ns - kMillisecond));
    ASSERT_FALSE(step({{0, stamp, counter++ % 16, true}}).faults.any());
  }
  // The ECU's last frame arrives, then the ECU goes silent and zeusd stalls for 300 ms; the
  // frame waited in the queue all that time.
  const std::int64_t received_real = at(mono + 5 * kMillisecond).real_ns;
  mono += 300 * kMillisecond;
  intake.begin_drain(at(mono));
  const auto stamp = intake.on_frame(frame(0x100, received_real));
  EXPECT_EQ(mono - stamp, 295 * kMillisecond);
  const safety::State before_stall = state;
  EXPECT_TRUE(step({{0, stamp, counter % 16, true}}).faults.has(safety::Fault::kRxLag));
  // Stamped with the drain time (what zeusd did), the same frame hid the gap.
  state = before_stall;
  EXPECT_FALSE(step({{0, mono, counter % 16, true}}).faults.any());
}

}  // namespace
}  // namespace zeus::daemon
