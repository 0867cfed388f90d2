#include "zeus/daemon/command_stamp.hpp"

#include <gtest/gtest.h>

namespace zeus::daemon {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kS = 1'000'000'000;
// Realistic clock values: monotonic since boot, realtime since 1970; mono + kOffset = real.
constexpr std::int64_t kMono = 5'000 * kS;
constexpr std::int64_t kOffset = 1'797'000'000 * kS;
constexpr ClockPair kNow{kMono, kMono + kOffset};

// A command the link took 2 ms ago, that the client made `transit` before that, taken by a
// step that started 1 ms ago; the previous command was stamped 12 ms ago.
CommandStampInputs command(std::int64_t transit_ns) {
  const std::int64_t received = kMono - 2 * kMs;
  return {.received_mono_ns = received,
          .sender_stamp_wall_ns = received - transit_ns + kOffset,
          .now = kNow,
          .previous_stamp_ns = kMono - 12 * kMs,
          .step_ns = kMono - 1 * kMs};
}

TEST(CommandStamp, TimeInTransitCountsAgainstTheCommand) {
  // Made 3 ms before it arrived: aged from when it was made, on the monotonic clock.
  EXPECT_EQ(command_stamp_mono(command(3 * kMs)), kMono - 5 * kMs);
}

TEST(CommandStamp, AClientClockAheadOfOursNeverMakesACommandYoungerThanItsArrival) {
  // "Made" 4 ms after it arrived (the client's clock runs ahead): the arrival counts.
  EXPECT_EQ(command_stamp_mono(command(-4 * kMs)), kMono - 2 * kMs);
  EXPECT_EQ(command_stamp_mono(command(0)), kMono - 2 * kMs);
}

TEST(CommandStamp, TheClientsStampIsCarriedOverByTheOffsetOfOurClocksNow) {
  // The same command read when the offset is 7 ms larger (realtime slewed ahead by 7 ms since
  // the previous reading) looks 7 ms older.
  CommandStampInputs in = command(3 * kMs);
  in.now.real_ns += 7 * kMs;
  in.previous_stamp_ns = 0;
  EXPECT_EQ(command_stamp_mono(in), kMono - 12 * kMs);
}

TEST(CommandStamp, NeverBeforeThePreviousCommandsStamp) {
  // Made 30 ms before it arrived, which is before the previous command (12 ms ago): the core
  // requires order, so it is stamped as the previous one, no earlier.
  EXPECT_EQ(command_stamp_mono(command(30 * kMs)), kMono - 12 * kMs);
  // Exactly at the previous stamp: kept.
  EXPECT_EQ(command_stamp_mono(command(10 * kMs)), kMono - 12 * kMs);
  // Just after it: its own time.
  EXPECT_EQ(command_stamp_mono(command(10 * kMs - 1)), kMono - 12 * kMs + 1);
}

TEST(CommandStamp, TheFirstCommandHasNoFloor) {
  CommandStampInputs in = command(30 * kMs);
  in.previous_stamp_ns = 0;
  EXPECT_EQ(command_stamp_mono(in), kMono - 32 * kMs);
}

TEST(CommandStamp, ACommandThatArrivedWhileTheStepDrainedTheBusIsStampedAtTheStepsTime) {
  // The step started at kMono - 1 ms and the command arrived after it, at kMono - 0.5 ms, while
  // the step read the bus: stamped with the step's own time, never later (the core would
  // reject it as from the future).
  CommandStampInputs in = command(0);
  in.received_mono_ns = kMono - kMs / 2;
  in.sender_stamp_wall_ns = in.received_mono_ns + kOffset;
  EXPECT_EQ(command_stamp_mono(in), in.step_ns);
  // Arrived exactly at the step's time: unchanged.
  in.received_mono_ns = in.step_ns;
  in.sender_stamp_wall_ns = in.step_ns + kOffset;
  EXPECT_EQ(command_stamp_mono(in), in.step_ns);
  // Made before the step though it arrived after it: its own time, which is before the step's.
  in.received_mono_ns = kMono - kMs / 2;
  in.sender_stamp_wall_ns = in.step_ns - 2 * kMs + kOffset;
  EXPECT_EQ(command_stamp_mono(in), in.step_ns - 2 * kMs);
}

TEST(CommandStamp, TheStepsTimeIsTheLastClamp) {
  // A previous stamp after this step's time cannot come from zeusd (steps only move forward);
  // if it did, the command would still not be dated after the step.
  CommandStampInputs in = command(3 * kMs);
  in.previous_stamp_ns = in.step_ns + 5 * kMs;
  EXPECT_EQ(command_stamp_mono(in), in.step_ns);
}

TEST(CommandStamp, OurRealtimeClockSteppedForwardCannotDateACommandBeforeItsPredecessor) {
  // NTP steps CLOCK_REALTIME 10 s forward between the client's stamp and this reading: the
  // command looks 10 s old, and is held at the previous command's stamp.
  CommandStampInputs in = command(3 * kMs);
  in.now.real_ns += 10 * kS;
  EXPECT_EQ(command_stamp_mono(in), in.previous_stamp_ns);
}

TEST(CommandStamp, OurRealtimeClockSteppedBackCannotMakeACommandYoungerThanItsArrival) {
  // CLOCK_REALTIME stepped 10 s back: the client's stamp looks 10 s in the future; the arrival
  // counts.
  CommandStampInputs in = command(3 * kMs);
  in.now.real_ns -= 10 * kS;
  EXPECT_EQ(command_stamp_mono(in), in.received_mono_ns);
}

TEST(CommandStamp, AClientClockFarBehindOursIsHeldAtThePreviousStamp) {
  // The client's clock is an hour behind (or it sent no stamp at all): held at the floor.
  EXPECT_EQ(command_stamp_mono(command(3'600 * kS)), kMono - 12 * kMs);
  CommandStampInputs unstamped = command(0);
  unstamped.sender_stamp_wall_ns = 0;
  EXPECT_EQ(command_stamp_mono(unstamped), kMono - 12 * kMs);
}

}  // namespace
}  // namespace zeus::daemon
