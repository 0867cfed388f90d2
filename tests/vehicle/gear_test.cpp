// The one gear name table: every gear goes letter -> value -> letter and word -> value -> word,
// in any case, and nothing else is a gear.
#include "zeus/vehicle/gear.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace zeus::vehicle {
namespace {

TEST(GearNames, EveryGearRoundTripsThroughBothSpellings) {
  ASSERT_EQ(kGearNames.size(), static_cast<std::size_t>(kGearCount));
  std::set<std::string> spellings;
  for (int i = 0; i < kGearCount; ++i) {
    const auto gear = static_cast<Gear>(i);
    EXPECT_EQ(kGearNames[static_cast<std::size_t>(i)].gear, gear);  // each value once, in order
    const std::string letter = to_string(gear);
    const std::string word = gear_word(gear);
    EXPECT_EQ(parse_gear(letter), gear) << letter;
    EXPECT_EQ(parse_gear(word), gear) << word;
    EXPECT_STREQ(to_string(*parse_gear(letter)), letter.c_str());
    EXPECT_STREQ(gear_word(*parse_gear(word)), word.c_str());
    spellings.insert(letter);
    spellings.insert(word);
  }
  EXPECT_EQ(spellings.size(), 9u);  // kNone is "none" both ways; the rest are all distinct
}

TEST(GearNames, TheSpellingsPeopleAndFilesUse) {
  EXPECT_STREQ(to_string(Gear::kDrive), "D");
  EXPECT_STREQ(gear_word(Gear::kDrive), "drive");
  EXPECT_STREQ(to_string(Gear::kNone), "none");
  EXPECT_EQ(parse_gear("d"), Gear::kDrive);
  EXPECT_EQ(parse_gear("Reverse"), Gear::kReverse);
  EXPECT_EQ(parse_gear("PARK"), Gear::kPark);
  EXPECT_EQ(parse_gear("none"), Gear::kNone);
  for (const char* bad : {"", "x", "?", "dr", "drivee", "P ", "parc"}) {
    EXPECT_EQ(parse_gear(bad), std::nullopt) << bad;
  }
  EXPECT_STREQ(to_string(static_cast<Gear>(9)), "?");
  EXPECT_STREQ(gear_word(static_cast<Gear>(9)), "?");
}

}  // namespace
}  // namespace zeus::vehicle
