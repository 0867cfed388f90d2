// The status view zeusctl prints (`status`, `watch`): what an operator must see at a glance.
#include "view.hpp"

#include <gtest/gtest.h>

namespace zeus::zeusctl {
namespace {

constexpr std::int64_t kNow = 10'000'000'000;

client::Status status_of(bool feedback_complete) {
  client::Status s;
  s.stamp_ns = kNow - 20'000'000;
  s.mode = client::Mode::kStandby;
  s.feedback_complete = feedback_complete;
  return s;
}

TEST(View, SaysWhenZeusdHasNotHeardTheCarYet) {
  const auto waiting = render_status(status_of(false), std::nullopt, kNow, "");
  EXPECT_NE(waiting.find("supervisor  STANDBY    status age 20 ms  waiting for every report "
                         "message (arm refused)"),
            std::string::npos)
      << waiting;
  const auto heard = render_status(status_of(true), std::nullopt, kNow, "");
  EXPECT_NE(heard.find("status age 20 ms  car heard"), std::string::npos) << heard;
  EXPECT_EQ(heard.find("waiting"), std::string::npos) << heard;
}

TEST(View, ShowsEveryModeByItsName) {
  for (const auto mode : safety::kModes) {
    auto s = status_of(true);
    s.mode = mode;
    const auto view = render_status(s, std::nullopt, kNow, "");
    EXPECT_NE(view.find(std::string("supervisor  ") + safety::to_string(mode) + " "),
              std::string::npos)
        << view;
  }
}

TEST(View, WithoutStatusNamesTheLikelyCause) {
  const auto none = render_status(std::nullopt, std::nullopt, kNow, "");
  EXPECT_NE(none.find("is zeusd running on this DDS domain?"), std::string::npos) << none;
  EXPECT_NE(none.find("vehicle     (no state received)"), std::string::npos) << none;
}

}  // namespace
}  // namespace zeus::zeusctl
