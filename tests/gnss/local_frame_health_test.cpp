// Local ENU frame (GeographicLib) with bias, and the health tracker with a fake clock.
#include <gtest/gtest.h>

#include <cmath>

#include "zeus/gnss/health_tracker.hpp"
#include "zeus/gnss/local_frame.hpp"

namespace zeus::gnss {
namespace {

using zeus::hal::HealthStatus;

TEST(LocalFrame, OriginMapsToMinusTheBias) {
  const LocalFrame frame({43.6629, -79.3957, 76.0, {0.7, 0.9, 1.2}});
  const auto e = frame.to_enu(43.6629, -79.3957, 76.0);
  EXPECT_NEAR(e.east_m, -0.7, 1e-9);
  EXPECT_NEAR(e.north_m, -0.9, 1e-9);
  EXPECT_NEAR(e.up_m, -1.2, 1e-9);
}

TEST(LocalFrame, OneArcMinuteNorthIsAboutANauticalMile) {
  const LocalFrame frame({43.6629, -79.3957, 76.0, {0, 0, 0}});
  const auto e = frame.to_enu(43.6629 + 1.0 / 60.0, -79.3957, 76.0);
  EXPECT_NEAR(e.north_m, 1852.0, 5.0);  // meridian arc at 43.7 deg: ~1853 m
  EXPECT_NEAR(e.east_m, 0.0, 1e-6);
  EXPECT_LT(e.up_m, 0.0);  // the earth curves away
}

TEST(LocalFrame, GeodeticRoundTripIsSubMillimetre) {
  const LocalFrame frame({-45.8775, 170.5001, 16.0, {0.7, 0.9, 1.2}});
  for (const Enu p : {Enu{0, 0, 0}, Enu{120.5, -33.25, 2.0}, Enu{-2500, 4000, -10}}) {
    const auto geo = frame.to_geodetic(p);
    const auto back = frame.to_enu(geo[0], geo[1], geo[2]);
    EXPECT_NEAR(back.east_m, p.east_m, 1e-4);
    EXPECT_NEAR(back.north_m, p.north_m, 1e-4);
    EXPECT_NEAR(back.up_m, p.up_m, 1e-4);
  }
}

TEST(LocalFrame, BadOriginIsRejectedNamingTheField) {
  try {
    LocalFrame frame({91.0, 0, 0, {0, 0, 0}});
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("origin_lat_deg"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LocalFrame({0, std::nan(""), 0, {0, 0, 0}}), std::invalid_argument);
}

constexpr std::int64_t kMs = 1'000'000;

TEST(HealthTracker, DeadBeforeTheFirstSampleThenOk) {
  HealthTracker t("gnss", 10.0);
  EXPECT_EQ(t.snapshot(5 * kMs).status, HealthStatus::kDead);
  t.on_sample(100 * kMs);
  EXPECT_EQ(t.snapshot(100 * kMs).status, HealthStatus::kOk);
}

TEST(HealthTracker, StaleExactlyAfterTwiceTheExpectedPeriod) {
  HealthTracker t("gnss", 10.0);  // 100 ms period
  for (int i = 0; i <= 20; ++i) t.on_sample(i * 100 * kMs);
  const std::int64_t last = 2000 * kMs;
  EXPECT_EQ(t.snapshot(last + 200 * kMs).status, HealthStatus::kOk);
  EXPECT_EQ(t.snapshot(last + 200 * kMs + 1).status, HealthStatus::kStale);
  EXPECT_NEAR(t.snapshot(last).measured_rate_hz, 10.0, 1.0);
}

TEST(HealthTracker, FreshErrorsAndLowRateDegrade) {
  HealthTracker t("gnss", 10.0);
  for (int i = 0; i <= 20; ++i) t.on_sample(i * 100 * kMs);
  t.set_counters(2000 * kMs, 3, 0);
  EXPECT_EQ(t.snapshot(2050 * kMs).status, HealthStatus::kDegraded);
  EXPECT_EQ(t.snapshot(2050 * kMs).errors, 3U);
  EXPECT_EQ(t.snapshot(3001 * kMs).status, HealthStatus::kStale);
  // Errors older than a second no longer degrade.
  for (int i = 21; i <= 31; ++i) t.on_sample(i * 100 * kMs);
  EXPECT_EQ(t.snapshot(3100 * kMs).status, HealthStatus::kOk);
  // A 10 Hz receiver delivering 6.7 Hz is late but not stale: degraded.
  HealthTracker trickle("gnss", 10.0);
  for (int i = 0; i <= 10; ++i) trickle.on_sample(i * 150 * kMs);
  EXPECT_EQ(trickle.snapshot(1550 * kMs).status, HealthStatus::kDegraded);
  EXPECT_NEAR(trickle.snapshot(1550 * kMs).measured_rate_hz, 6.0, 1.0);
}

}  // namespace
}  // namespace zeus::gnss
