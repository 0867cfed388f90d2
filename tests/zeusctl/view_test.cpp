// The status view zeusctl prints (`status`, `watch`): what an operator must see at a glance.
#include "view.hpp"

#include <gtest/gtest.h>

#include <cmath>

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

TEST(View, TransformsShowTheirFramesTranslationQuaternionAndAngles) {
  interface::StaticTransform mount {
    "base_link", "lidar", {
      {1.2, 0.0, 1.9}, {
        0.0, 0.0, 0.0, 1.0
      }
    }
  };
  // 90 degrees about z: x, y, z, w = 0, 0, sin 45, cos 45.
  const double h = std::sqrt(0.5);
  interface::StaticTransform camera {
    "lidar", "front", {
      {0.3, 0.0, -0.4}, {
        0.0, 0.0, h, h
      }
    }
  };
  const std::string text = render_transforms({mount, camera});
  EXPECT_NE(text.find("tf_static   2 transforms"), std::string::npos) << text;
  EXPECT_NE(text.find("  base_link -> lidar\n    translation [1.2000, 0.0000, 1.9000] m"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("rpy [0.000, 0.000, 90.000] deg"), std::string::npos) << text;
  EXPECT_NE(render_transforms({}).find("none received"), std::string::npos);
  const std::string lookup = render_lookup("lidar", "front", camera.transform);
  EXPECT_NE(lookup.find("front in lidar (p_lidar = T * p_front)"), std::string::npos) << lookup;
  EXPECT_NE(lookup.find("[ 0.000000000 -1.000000000  0.000000000  0.300000000]"), std::string::npos)
      << lookup;
}

}  // namespace
}  // namespace zeus::zeusctl
