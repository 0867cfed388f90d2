// The zeusctl action language: chains with repeated steps, values and their bounds, and
// usage errors that name the word at fault before anything is sent.
#include "actions.hpp"

#include <gtest/gtest.h>

namespace zeus::zeusctl {
namespace {

ParsedChain parse(const std::string& line, bool shell = false) {
  return parse_actions(split_words(line), shell);
}

TEST(Actions, ChainWithRepeatedStepsKeepsOrderAndValues) {
  const auto c =
      parse("arm engage steer 5 hold --for 1.5 steer -2.5 hold 2 gear d accel 0.5 estop");
  ASSERT_EQ(c.error, "");
  ASSERT_EQ(c.actions.size(), 9u);
  EXPECT_EQ(c.actions[0].verb, Verb::kArm);
  EXPECT_EQ(c.actions[1].verb, Verb::kEngage);
  EXPECT_EQ(c.actions[2].verb, Verb::kSteer);
  EXPECT_DOUBLE_EQ(c.actions[2].value, 5.0);
  EXPECT_EQ(c.actions[3].verb, Verb::kHold);
  EXPECT_DOUBLE_EQ(c.actions[3].value, 1.5);
  EXPECT_EQ(c.actions[3].text, "hold --for 1.5");
  EXPECT_EQ(c.actions[4].verb, Verb::kSteer);
  EXPECT_DOUBLE_EQ(c.actions[4].value, -2.5);
  EXPECT_DOUBLE_EQ(c.actions[5].value, 2.0);
  EXPECT_EQ(c.actions[6].gear, vehicle::Gear::kDrive);
  EXPECT_DOUBLE_EQ(c.actions[7].value, 0.5);
  EXPECT_EQ(c.actions[8].verb, Verb::kEstop);
}

TEST(Actions, TfListsOrLooksUpTwoFrames) {
  const auto all = parse("tf status");
  ASSERT_EQ(all.error, "");
  ASSERT_EQ(all.actions.size(), 2u);
  EXPECT_EQ(all.actions[0].verb, Verb::kTf);
  EXPECT_EQ(all.actions[0].tf_parent, "");
  const auto one = parse("tf base_link front watch --count 1");
  ASSERT_EQ(one.error, "");
  ASSERT_EQ(one.actions.size(), 2u);
  EXPECT_EQ(one.actions[0].tf_parent, "base_link");
  EXPECT_EQ(one.actions[0].tf_child, "front");
  EXPECT_EQ(one.actions[0].text, "tf base_link front");
  EXPECT_EQ(parse("tf base_link").error,
            "tf base_link: expected two frames, PARENT CHILD (or none to list them all)");
  EXPECT_EQ(parse("tf base_link status").error,
            "tf base_link: expected two frames, PARENT CHILD (or none to list them all)");
}

TEST(Actions, WatchOptions) {
  const auto c = parse("watch --rate 20 --count 3 status");
  ASSERT_EQ(c.error, "");
  ASSERT_EQ(c.actions.size(), 2u);
  EXPECT_DOUBLE_EQ(c.actions[0].watch_hz, 20.0);
  EXPECT_EQ(c.actions[0].watch_count, 3);
  EXPECT_EQ(c.actions[1].verb, Verb::kStatus);
}

TEST(Actions, ValuesAtTheirBoundsPassAndBeyondAreNamed) {
  EXPECT_EQ(parse("steer 90 steer -90 brake 0 brake 1 accel -15 hold 0").error, "");
  EXPECT_EQ(parse("steer 90.5").error, "steer: 90.5 is outside [-90, 90] degrees");
  EXPECT_EQ(parse("brake 1.1").error, "brake: 1.1 is outside [0, 1] fraction of full braking");
  EXPECT_EQ(parse("accel 16").error, "accel: 16 is outside [-15, 15] m/s^2");
  EXPECT_EQ(parse("hold --for -1").error, "hold: -1 is outside [0, 3600] seconds");
  EXPECT_EQ(parse("watch --rate 100").error, "watch --rate: '100' is not in [0.5, 50] per second");
  EXPECT_EQ(parse("watch --count 1.5").error, "watch --count: '1.5' is not a whole number >= 0");
}

TEST(Actions, UsageErrorsNameTheWordAndDropTheWholeChain) {
  auto c = parse("arm engage steer 5 stear 0");
  EXPECT_EQ(c.error, "unknown action 'stear'");
  EXPECT_TRUE(c.actions.empty());  // nothing of a bad chain runs, not even `arm`
  EXPECT_EQ(parse("arm steer").error, "steer: expected a value in [-90, 90] degrees");
  EXPECT_EQ(parse("steer five").error, "steer: 'five' is not a number (degrees)");
  EXPECT_EQ(parse("steer nan").error, "steer: 'nan' is not a number (degrees)");
  EXPECT_EQ(parse("steer 5x").error, "steer: '5x' is not a number (degrees)");
  EXPECT_EQ(parse("gear X").error, "gear: expected P, R, N or D, got 'X'");
  EXPECT_EQ(parse("gear none").error, "gear: expected P, R, N or D, got 'none'");  // no gear
  EXPECT_EQ(parse("gear Reverse").actions.at(0).gear, vehicle::Gear::kReverse);
  EXPECT_EQ(parse("gear").error, "gear: expected P, R, N or D");
  EXPECT_EQ(parse("hold --for").error, "hold: expected a value in [0, 3600] seconds");
  EXPECT_EQ(parse("").error, "no action given");
}

TEST(Actions, ShellOnlyAndCommandLineOnlyWords) {
  EXPECT_EQ(parse("shell").error, "");
  EXPECT_EQ(parse("arm shell").error, "'shell' must be the only action");
  EXPECT_EQ(parse("shell", true).error, "'shell' must be the only action");
  EXPECT_EQ(parse("quit").error, "'quit' works only inside `zeusctl shell`");
  EXPECT_EQ(parse("quit", true).actions.front().verb, Verb::kQuit);
  EXPECT_EQ(parse("help", true).actions.front().verb, Verb::kHelp);
}

TEST(Actions, LocalStopsTakeTheirSocket) {
  auto c = parse("estop --local arm disengage --local --socket /run/x.sock reset --local estop");
  ASSERT_EQ(c.error, "");
  ASSERT_EQ(c.actions.size(), 5u);
  EXPECT_TRUE(c.actions[0].local);
  EXPECT_EQ(c.actions[0].socket, "");
  EXPECT_EQ(c.actions[0].text, "estop --local");
  EXPECT_FALSE(c.actions[1].local);
  EXPECT_EQ(c.actions[2].verb, Verb::kDisengage);
  EXPECT_TRUE(c.actions[2].local);
  EXPECT_EQ(c.actions[2].socket, "/run/x.sock");
  EXPECT_EQ(c.actions[3].verb, Verb::kReset);
  EXPECT_TRUE(c.actions[3].local);
  EXPECT_FALSE(c.actions[4].local);
  EXPECT_EQ(parse("estop --local --socket").error, "estop --local --socket: expected a path");
  EXPECT_EQ(parse("estop --socket /x").error, "estop --socket: only with --local");
  EXPECT_EQ(parse("arm --local").error, "unknown action '--local'");
}

TEST(Actions, SplitWordsAtAnyBlank) {
  EXPECT_EQ(split_words("  steer\t5  hold --for 1\r\n"),
            (std::vector<std::string>{"steer", "5", "hold", "--for", "1"}));
  EXPECT_TRUE(split_words(" \t ").empty());
}

}  // namespace
}  // namespace zeus::zeusctl
