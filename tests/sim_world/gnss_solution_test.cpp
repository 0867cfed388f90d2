// What the simulated receiver's solution says on the wire, read back by the driver's own
// decoder: each fix kind in NMEA and in OEM7 (binary and ASCII) arrives as that fix type, with
// no position when there is no fix; and the solution model's noise per quality.
#include <gtest/gtest.h>

#include <cmath>
#include <variant>

#include "zeus/gnss/decoder.hpp"
#include "zeus/gnss_sim/emitter.hpp"
#include "zeus/sim_world/gnss_model.hpp"

namespace zeus::sim_world {
namespace {

using gnss_sim::FixKind;

// The fixes the driver's decoder makes of a few epochs of this solution.
std::vector<gnss::GnssFix> decoded(gnss_sim::WireProtocol protocol, FixKind kind) {
  gnss_sim::EmitterOptions options;
  options.protocol = protocol;
  gnss_sim::Emitter emitter(options);
  gnss::GnssDecoder decoder;
  std::vector<gnss::GnssFix> fixes;
  gnss_sim::TrajectoryPoint p;
  p.lat_deg = 43.6629;
  p.lon_deg = -79.3957;
  p.alt_hae_m = 76;
  p.east_mps = 5;
  constexpr std::int64_t kUtc = 1'767'225'600'000'000'000;
  for (int k = 0; k < 3; ++k) {
    const auto bytes = emitter.epoch(p, kUtc + k * 100'000'000LL, {kind, 0.3, 10, 1.0});
    decoder.feed(bytes, k, [&](const gnss::GnssSample& s) {
      if (const auto* fix = std::get_if<gnss::GnssFix>(&s)) fixes.push_back(*fix);
    });
  }
  decoder.finish([&](const gnss::GnssSample& s) {
    if (const auto* fix = std::get_if<gnss::GnssFix>(&s)) fixes.push_back(*fix);
  });
  return fixes;
}

TEST(SimWorldGnss, EachSolutionReadsBackAsItsFixTypeInEveryProtocol) {
  const std::pair<FixKind, gnss::FixType> kinds[] = {{FixKind::kRtkFixed, gnss::FixType::kRtkFixed},
                                                     {FixKind::kFloat, gnss::FixType::kRtkFloat},
                                                     {FixKind::kSingle, gnss::FixType::kAutonomous},
                                                     {FixKind::kNone, gnss::FixType::kNone}};
  for (const auto protocol : {gnss_sim::WireProtocol::kNmea, gnss_sim::WireProtocol::kOem7Binary,
                              gnss_sim::WireProtocol::kOem7Ascii}) {
    for (const auto& [kind, type] : kinds) {
      SCOPED_TRACE(std::string(gnss_sim::to_string(kind)) + " protocol " +
                   std::to_string(static_cast<int>(protocol)));
      const auto fixes = decoded(protocol, kind);
      if (kind == FixKind::kNone) {
        // No fix is never read as one (NMEA without a position publishes no fix at all).
        for (const auto& f : fixes) EXPECT_EQ(f.type, gnss::FixType::kNone);
        continue;
      }
      // The position fix: BESTPOS for OEM7 (INSPVAX carries the INS solution), GGA for NMEA.
      const gnss::GnssFix* fix = nullptr;
      for (const auto& f : fixes)
        if (f.oem7_message_id == 0 || f.oem7_message_id == 42) fix = &f;
      ASSERT_NE(fix, nullptr);
      EXPECT_EQ(fix->type, type) << gnss::to_string(fix->type);
      EXPECT_NEAR(fix->lat_deg, 43.6629, 1e-7);
    }
  }
}

TEST(SimWorldGnss, NoisePerQualityAndADriftingBiasOutsideRtk) {
  GnssNoise noise;
  noise.single_after_outage_s = 1000;  // single point for the whole run
  GnssModel single(noise, 7);
  GnssModel rtk(GnssNoise{}, 7);
  double rtk_sq = 0, single_sq = 0;
  const int n = 3000;
  single.epoch(0, false);  // lose the sky once: single point from then on
  for (int k = 1; k <= n; ++k) {
    const double t = k * 0.1;
    const GnssSample r = rtk.epoch(t, true);
    const GnssSample s = single.epoch(t, true);
    ASSERT_EQ(r.solution.kind, FixKind::kRtkFixed);
    ASSERT_EQ(s.solution.kind, FixKind::kSingle);
    rtk_sq += dot(r.error_m, r.error_m);
    single_sq += dot(s.error_m, s.error_m);
  }
  // RTK: 2 cm per axis; single point: 1.5 m white plus a bias of ~0.7/0.9 m drifting over
  // 300 s (the 300 s run sees part of it).
  EXPECT_NEAR(std::sqrt(rtk_sq / n / 2), 0.02, 0.003);
  EXPECT_GT(std::sqrt(single_sq / n / 2), 1.4);
  EXPECT_LT(std::sqrt(single_sq / n / 2), 2.5);
  // The same seed gives the same errors.
  GnssModel again(GnssNoise{}, 7);
  GnssModel other(GnssNoise{}, 8);
  EXPECT_EQ(again.epoch(0.1, true).error_m.x, GnssModel(GnssNoise{}, 7).epoch(0.1, true).error_m.x);
  EXPECT_NE(again.epoch(0.2, true).error_m.x, other.epoch(0.2, true).error_m.x);
}

}  // namespace
}  // namespace zeus::sim_world
