// Every enum has a name; a corrupt value prints "?" instead of crashing.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "zeus/safety/core.hpp"

namespace zeus::safety {
namespace {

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
  expect_all_named<Request>(kRequestCount);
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

TEST(Strings, EventOfEveryRequest) {
  for (int i = 0; i < kRequestCount; ++i) {
    EXPECT_EQ(static_cast<int>(event_of(static_cast<Request>(i))), i);
  }
  EXPECT_EQ(event_of(static_cast<Request>(99)), Event::kEstop);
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
