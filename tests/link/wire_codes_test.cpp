// The core's modes, requests and gears as wire codes: every value goes name -> value -> code ->
// value -> name unchanged, and no other code is taken for one.
#include "zeus/link/wire_codes.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace zeus::link {
namespace {

TEST(WireCodes, EveryModeRoundTripsThroughItsNameAndItsCode) {
  std::set<int> codes;
  for (const auto mode : safety::kModes) {
    const std::string name = safety::to_string(mode);
    const auto parsed = safety::parse_mode(name);
    ASSERT_TRUE(parsed) << name;
    const auto back = mode_from_wire(to_wire(*parsed));
    ASSERT_TRUE(back) << name;
    EXPECT_EQ(*back, mode) << name;
    EXPECT_EQ(safety::to_string(*back), name);
    codes.insert(to_wire(mode));
  }
  EXPECT_EQ(codes.size(), safety::kModes.size());
  for (int code = 0; code < 256; ++code) {
    EXPECT_EQ(mode_from_wire(static_cast<std::uint8_t>(code)).has_value(), codes.contains(code))
        << code;
  }
}

TEST(WireCodes, EveryRequestRoundTripsThroughItsNameAndItsCode) {
  std::set<int> codes;
  for (const auto request : safety::kRequests) {
    const std::string name = safety::to_string(request);
    const auto parsed = safety::parse_request(name);
    ASSERT_TRUE(parsed) << name;
    const auto back = request_from_wire(to_wire(*parsed));
    ASSERT_TRUE(back) << name;
    EXPECT_EQ(*back, request) << name;
    EXPECT_EQ(safety::to_string(*back), name);
    codes.insert(to_wire(request));
  }
  EXPECT_EQ(codes.size(), safety::kRequests.size());
  EXPECT_FALSE(codes.contains(0));  // a zeroed sample asks for nothing
  for (int code = 0; code < 256; ++code) {
    EXPECT_EQ(request_from_wire(static_cast<std::uint8_t>(code)).has_value(), codes.contains(code))
        << code;
  }
}

TEST(WireCodes, EveryGearRoundTripsThroughItsNamesAndItsCode) {
  std::set<int> codes;
  for (const auto& name : vehicle::kGearNames) {
    const auto back = gear_from_wire(to_wire(*vehicle::parse_gear(name.letter)));
    ASSERT_TRUE(back) << name.letter;
    EXPECT_EQ(*back, name.gear) << name.letter;
    EXPECT_STREQ(vehicle::to_string(*back), name.letter);
    EXPECT_STREQ(vehicle::gear_word(*gear_from_wire(to_wire(*vehicle::parse_gear(name.word)))),
                 name.word);
    codes.insert(to_wire(name.gear));
  }
  EXPECT_EQ(codes.size(), vehicle::kGearNames.size());
  EXPECT_FALSE(codes.contains(zeus_msgs_msg_Command_Constants_GEAR_UNCHANGED));
  for (int code = 0; code < 256; ++code) {
    EXPECT_EQ(gear_from_wire(static_cast<std::uint8_t>(code)).has_value(), codes.contains(code))
        << code;
  }
}

TEST(WireCodes, TheIdlConstantsAreTheCodes) {
  EXPECT_EQ(to_wire(safety::Mode::kSafeStop), zeus_msgs_msg_Mode_Constants_SAFE_STOP);
  EXPECT_EQ(to_wire(safety::Request::kEstop), zeus_msgs_msg_Request_Constants_ESTOP);
  EXPECT_EQ(mode_from_wire(zeus_msgs_msg_Mode_Constants_FAULT), safety::Mode::kFault);
  EXPECT_EQ(request_from_wire(zeus_msgs_msg_Request_Constants_ARM), safety::Request::kArm);
  EXPECT_EQ(to_wire(vehicle::Gear::kDrive), zeus_msgs_msg_Gear_Constants_DRIVE);
  EXPECT_EQ(gear_from_wire(zeus_msgs_msg_Gear_Constants_UNKNOWN), vehicle::Gear::kNone);
}

}  // namespace
}  // namespace zeus::link
