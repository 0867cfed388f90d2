// Every enum has a name; a corrupt value prints "?" instead of crashing.
#include <gtest/gtest.h>

#include <array>
#include <set>
#include <string>
#include <utility>

#include "zeus/safety/core.hpp"

namespace zeus::safety {
namespace {

// Every value of `values` has its own name, and parse(name) gives the value back.
template <class E, std::size_t N, class Parse>
void expect_round_trip(const std::array<E, N>& values, Parse parse) {
  std::set<std::string> names;
  for (const E value : values) {
    const std::string name = to_string(value);
    EXPECT_NE(name, "?") << static_cast<int>(value);
    names.insert(name);
    EXPECT_EQ(parse(name), value) << name;
    EXPECT_EQ(to_string(*parse(name)), name);
  }
  EXPECT_EQ(names.size(), N);
  EXPECT_EQ(parse("?"), std::nullopt);
  EXPECT_EQ(parse(""), std::nullopt);
}

template <class E>
void expect_all_named(int count) {
  std::set<std::string> names;
  for (int i = 0; i < count; ++i) {
    const std::string name = to_string(static_cast<E>(i));
    EXPECT_NE(name, "?") << i;
    names.insert(name);
  }
  EXPECT_EQ(names.size(), static_cast<std::size_t>(count));
  EXPECT_STREQ(to_string(static_cast<E>(200)), "?");
}

TEST(Strings, EveryEnumValueHasADistinctName) {
  expect_all_named<Mode>(kModeCount);
  expect_all_named<Gear>(kGearCount);
  expect_all_named<HealthReaction>(4);
  expect_all_named<Refusal>(10);
  expect_all_named<CommandField>(5);
  expect_all_named<Fault>(kFaultCount);
  expect_all_named<Bound>(kBoundCount);
  expect_all_named<Event>(kEventCount);
  expect_all_named<BusHealth>(kBusHealthCount);
}

TEST(Strings, HealthReactionParsesBackFromItsName) {
  for (int i = 0; i < 4; ++i) {
    const auto reaction = static_cast<HealthReaction>(i);
    EXPECT_EQ(parse_health_reaction(to_string(reaction)), reaction) << i;
  }
  EXPECT_EQ(parse_health_reaction("safe-stop"), std::nullopt);
  EXPECT_EQ(parse_health_reaction("Warn"), std::nullopt);
  EXPECT_EQ(parse_health_reaction(""), std::nullopt);
  EXPECT_EQ(parse_health_reaction("?"), std::nullopt);
}

TEST(Strings, ModesAndRequestsParseBackFromTheirNames) {
  ASSERT_EQ(kModes.size(), static_cast<std::size_t>(kModeCount));
  for (int i = 0; i < kModeCount; ++i) EXPECT_EQ(static_cast<int>(kModes[i]), i);  // each once
  expect_round_trip(kModes, parse_mode);
  expect_round_trip(kRequests, parse_request);
  EXPECT_EQ(to_string(Mode::kSafeStop), std::string("SAFE_STOP"));
  EXPECT_EQ(to_string(Request::kEstop), std::string("estop"));
  EXPECT_EQ(parse_mode("engaged"), std::nullopt);  // exactly the name, as logged
  EXPECT_EQ(parse_request("ESTOP"), std::nullopt);
  EXPECT_STREQ(to_string(static_cast<Request>(0)), "?");  // 0 is no request
  EXPECT_STREQ(to_string(static_cast<Request>(200)), "?");
}

TEST(Strings, EventOfEveryRequest) {
  const std::array<std::pair<Request, Event>, kRequests.size()> expected{{
      {Request::kArm, Event::kArm},
      {Request::kDisarm, Event::kDisarm},
      {Request::kEngage, Event::kEngage},
      {Request::kDisengage, Event::kDisengage},
      {Request::kReset, Event::kReset},
      {Request::kEstop, Event::kEstop},
  }};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(kRequests[i], expected[i].first);
    EXPECT_EQ(event_of(expected[i].first), expected[i].second) << to_string(expected[i].first);
  }
  EXPECT_EQ(event_of(static_cast<Request>(99)), Event::kEstop);
  EXPECT_EQ(event_of(static_cast<Request>(0)), Event::kEstop);
}

TEST(Strings, FaultSetOperations) {
  FaultSet a;
  EXPECT_FALSE(a.any());
  a.set(Fault::kRxLag);
  FaultSet b;
  b.set(Fault::kEstop);
  a.merge(b);
  EXPECT_TRUE(a.has(Fault::kRxLag));
  EXPECT_TRUE(a.has(Fault::kEstop));
  EXPECT_FALSE(a.has(Fault::kRxCounter));
  EXPECT_EQ(a.bits(), (1u << 2) | (1u << 8));
  EXPECT_FALSE(a == b);
  a.clear();
  EXPECT_EQ(a, FaultSet{});
}

}  // namespace
}  // namespace zeus::safety
