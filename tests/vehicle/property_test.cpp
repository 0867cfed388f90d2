// Frame-level property test: random command streams through the real safety core
// with the real zeus_dbw encoder; every frame that leaves step() is decoded again by the
// ECU-side decoder and must be on the whitelist, carry a valid counter and checksum, and keep
// angle, steering rate, lateral acceleration/jerk, acceleration and jerk inside the envelope.
// ZEUS_PROPERTY_STREAMS raises the stream count (./zeus perf runs 10^6).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "test_util.hpp"
#include "zeus/dbc/integrity.hpp"
#include "zeus/safety/core.hpp"
#include "zeus/vehicle/ecu.hpp"
#include "zeus/vehicle_adapter/decoder.hpp"
#include "zeus/vehicle_adapter/encoder.hpp"
#include "zeus/vehicle_adapter/tx_decoder.hpp"

namespace zeus::vehicle {
namespace {

using vehicle_adapter::FeedbackDecoder;
using vehicle_adapter::ProfileCommandDecoder;
using vehicle_adapter::ProfileEncoder;
using vehicle_adapter::SafetyProfile;

constexpr safety::TimeNs kPeriod = 10 * safety::kMillisecond;
constexpr double kDt = 0.01;
constexpr int kStepsPerStream = 12;  // arm, engage, then 10 random commands
// Quantisation of the DBC signals (one raw step) plus rounding.
constexpr double kSteerEps = 2.5e-4;
constexpr double kAccelEps = 2.5e-3;

// Sanitizers slow the core ~10x: the CI's ASan/UBSan tree runs 10^4 streams, Release 10^5.
#if defined(__SANITIZE_ADDRESS__)
#define ZEUS_PROPERTY_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(undefined_behavior_sanitizer)
#define ZEUS_PROPERTY_SANITIZED 1
#endif
#endif
#ifdef ZEUS_PROPERTY_SANITIZED
constexpr std::uint64_t kDefaultStreams = 10'000;
#else
constexpr std::uint64_t kDefaultStreams = 100'000;
#endif

std::uint64_t stream_count() {
  if (const char* env = std::getenv("ZEUS_PROPERTY_STREAMS")) {
    const auto n = std::strtoull(env, nullptr, 10);
    if (n > 0) return n;
  }
  return kDefaultStreams;
}

std::size_t idx(CommandQuantity q) {
  return static_cast<std::size_t>(q);
}
std::size_t idx(ReportQuantity q) {
  return static_cast<std::size_t>(q);
}

// What the last enabled frames said, to check rates between consecutive frames.
struct Last {
  bool valid = false;
  double value = 0.0;
};

class PropertyHarness {
 public:
  PropertyHarness()
      : profile_(testing::load_or_die(testing::zeus_dbw_yaml())),
        encoder_(make_encoder(profile_)),
        command_decoder_(profile_.car),
        ecu_(profile_.car),
        reports_(profile_.car),
        feedback_(profile_.car) {
    config_ = profile_.core_config(kPeriod);
    config_.encoder = &encoder_;
    config_.decoder = &command_decoder_;
    if (const auto valid = safety::validate(config_); !valid) {
      throw std::runtime_error(valid.error_message());
    }
    report_counters_.assign(profile_.car.reports.size(), 0);
    last_counter_.assign(profile_.car.commands.size(), -1);
  }

  static ProfileEncoder make_encoder(const SafetyProfile& p) {
    auto e = ProfileEncoder::create(p, kPeriod);
    if (!e) throw std::runtime_error(e.error_message());
    return std::move(e).value();
  }

  void run_stream(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    safety::State state;
    // The plant: speed evolves with what the core asks, steering follows it exactly.
    double speed = unit(rng) < 0.2 ? 0.0 : 35.0 * unit(rng);
    double steer = 0.0;
    std::fill(last_counter_.begin(), last_counter_.end(), -1);
    last_steer_ = {};
    last_propulsion_ = {};
    last_brake_ = {};
    bool command_silent = false;

    for (int k = 0; k < kStepsPerStream; ++k) {
      const safety::TimeNs now = now_ns_;
      now_ns_ += kPeriod;
      // Feedback for this step, as real frames through the real decoder.
      ReportValues rv{};
      rv[idx(ReportQuantity::kSpeed)] = speed;
      rv[idx(ReportQuantity::kSteerAngle)] = steer;
      rv[idx(ReportQuantity::kGear)] = 4.0;
      // The ECU follows our enable request, and its wheels agree with its speed (the core
      // cross-checks both).
      rv[idx(ReportQuantity::kDbwEnabled)] = state.last_sent.enable ? 1.0 : 0.0;
      for (const auto w : {ReportQuantity::kWheelSpeedFL, ReportQuantity::kWheelSpeedFR,
                           ReportQuantity::kWheelSpeedRL, ReportQuantity::kWheelSpeedRR}) {
        rv[idx(w)] = speed;
      }
      const bool override_now = k > 2 && unit(rng) < 0.01;
      rv[idx(ReportQuantity::kDriverTorque)] = override_now ? 5.0 : 0.0;
      events_.clear();
      for (std::size_t i = 0; i < profile_.car.reports.size(); ++i) {
        const auto frame = reports_.encode(i, rv, 0, report_counters_[i]);
        report_counters_[i] = (report_counters_[i] + 1) % 16;
        if (auto e = feedback_.decode(frame, now)) events_.push_back(*e);
      }

      safety::Inputs inputs;
      inputs.report = feedback_.report();
      inputs.rx_events = events_;
      requests_.clear();
      if (k == 0) requests_.push_back(safety::Request::kArm);
      if (k == 1) requests_.push_back(safety::Request::kEngage);
      if (k > 2 && unit(rng) < 0.01) requests_.push_back(safety::Request::kDisengage);
      inputs.requests = requests_;
      if (k > 2 && unit(rng) < 0.05) command_silent = !command_silent;  // staleness episodes
      if (k < 2 || !command_silent) inputs.command = random_command(rng, now, k < 2);

      const auto result = safety::step(config_, state, inputs, now);
      state = result.state;
      ++steps_;
      // The real profile's frames always say the actuation: no false positive of the check.
      ASSERT_FALSE(result.outputs.faults.has(safety::Fault::kTxMismatch)) << "step " << k;
      if (state.mode == safety::Mode::kEngaged) ++engaged_steps_;
      if (state.mode == safety::Mode::kSafeStop) ++safe_stop_steps_;
      check_frames(result.outputs, speed, state.mode == safety::Mode::kSafeStop);
      // Plant update from what was actually sent.
      if (result.outputs.actuation.enable) {
        steer = result.outputs.actuation.steer_angle_rad;
        speed = std::max(0.0, speed + result.outputs.actuation.accel_mps2 * kDt);
      }
      if (::testing::Test::HasFailure()) return;
    }
  }

  std::uint64_t frames() const { return frames_; }
  std::uint64_t enabled_frames() const { return enabled_frames_; }
  std::uint64_t steps() const { return steps_; }
  std::uint64_t engaged_steps() const { return engaged_steps_; }
  std::uint64_t safe_stop_steps() const { return safe_stop_steps_; }
  std::uint64_t clamped_steer() const { return clamped_steer_; }

 private:
  safety::Command random_command(std::mt19937_64& rng, safety::TimeNs now, bool tame) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    safety::Command c;
    c.stamp_ns = now;
    c.sequence = ++sequence_;
    const double r = unit(rng);
    if (tame) {
      c.steer_angle_rad = 0.0;
      c.accel_mps2 = 0.0;
    } else if (r < 0.6) {  // plausible commands
      c.steer_angle_rad = (unit(rng) - 0.5) * 1.2;
      c.accel_mps2 = -4.0 + 6.5 * unit(rng);
      c.brake_decel_mps2 = unit(rng) < 0.2 ? 5.0 * unit(rng) : 0.0;
    } else if (r < 0.9) {  // wild but finite
      c.steer_angle_rad = (unit(rng) - 0.5) * 40.0;
      c.accel_mps2 = (unit(rng) - 0.5) * 100.0;
      c.brake_decel_mps2 = (unit(rng) - 0.3) * 50.0;
    } else {  // garbage the core must reject
      const double bad[] = {std::nan(""), std::numeric_limits<double>::infinity(),
                            -std::numeric_limits<double>::infinity(), 1e308};
      const auto which = static_cast<std::size_t>(unit(rng) * 4.0) % 4;
      if (unit(rng) < 0.5) {
        c.steer_angle_rad = bad[which];
      } else {
        c.accel_mps2 = bad[which];
      }
    }
    const double g = unit(rng);
    c.gear = g < 0.9 ? safety::Gear::kNone
                     : static_cast<safety::Gear>(static_cast<int>(unit(rng) * 5.0) % 5);
    return c;
  }

  void check_frames(const safety::Outputs& out, double speed, bool safe_stop) {
    const auto& lim = profile_.limits;
    const auto whitelist = config_.tx_whitelist;
    bool steer_seen = false;
    for (const auto& frame : out.frames) {
      ++frames_;
      bool listed = false;
      for (const auto& tx : whitelist) {
        listed =
            listed || (tx.id == frame.id && tx.extended == frame.extended && tx.len == frame.len);
      }
      ASSERT_TRUE(listed) << "frame 0x" << std::hex << frame.id << " not on the whitelist";
      const auto rx = ecu_.decode(frame);
      ASSERT_TRUE(rx.has_value());
      ASSERT_TRUE(rx->checksum_ok) << "bad checksum on 0x" << std::hex << frame.id;
      auto& last_counter = last_counter_[rx->message];
      ASSERT_TRUE(rx->counter.has_value());
      if (last_counter >= 0) {
        ASSERT_EQ(*rx->counter, static_cast<std::uint64_t>((last_counter + 1) % 16))
            << profile_.car.commands[rx->message].name;
      }
      last_counter = static_cast<int>(*rx->counter);

      const auto& v = ecu_.message_values(rx->message);
      const auto& name = profile_.car.commands[rx->message].name;
      if (name == "DBW_SteeringCmd") {
        steer_seen = true;
        if (v[idx(CommandQuantity::kSteerActive)] < 0.5) {
          last_steer_.valid = false;
          continue;
        }
        ++enabled_frames_;
        const double angle = v[idx(CommandQuantity::kSteerAngle)];
        ASSERT_LE(std::abs(angle), lim.steer_angle_max_rad + kSteerEps) << "angle " << angle;
        if (last_steer_.valid) {
          const double rate = std::abs(angle - last_steer_.value) / kDt;
          ASSERT_LE(rate, safety::max_steer_rate_radps(lim, speed) + kSteerEps / kDt)
              << "steer rate at " << speed << " m/s";
          // Lateral acceleration: inside the envelope, or never moving further out of it
          // (after a speed rise the angle can only come back at the allowed rate).
          const double v2 = speed * speed;
          const double lat = v2 * std::abs(safety::curvature_from_steer(lim, angle));
          const double lat_last =
              v2 * std::abs(safety::curvature_from_steer(lim, last_steer_.value));
          const double lat_eps = v2 * kSteerEps / lim.wheelbase_m + 1e-9;
          ASSERT_LE(lat, std::max(lim.lat_accel_max_mps2, lat_last) + lat_eps)
              << "lateral accel at " << speed << " m/s, angle " << angle;
          const double jerk = v2 *
                              std::abs(safety::curvature_from_steer(lim, angle) -
                                       safety::curvature_from_steer(lim, last_steer_.value)) /
                              kDt;
          ASSERT_LE(jerk, lim.lat_jerk_max_mps3 + lat_eps / kDt) << "lateral jerk";
          if (std::abs(angle - last_steer_.value) > kSteerEps) ++clamped_steer_;
        }
        last_steer_ = {true, angle};
      } else if (name == "DBW_AccelCmd") {
        if (v[idx(CommandQuantity::kLongActive)] < 0.5) {
          last_propulsion_.valid = false;
          continue;
        }
        const double p = v[idx(CommandQuantity::kPropulsion)];
        ASSERT_LE(p, lim.accel_max_mps2 + kAccelEps);
        ASSERT_GE(p, std::max(lim.accel_min_mps2, lim.propulsion_min_mps2) - kAccelEps);
        if (safe_stop) {
          ASSERT_LE(p, kAccelEps) << "propulsion in a safe stop";
        }
        if (last_propulsion_.valid) {
          const double jerk = (p - last_propulsion_.value) / kDt;
          ASSERT_LE(jerk, std::max(lim.jerk_up_max_mps3, lim.safe_stop_jerk_mps3) + kAccelEps / kDt)
              << "jerk up";
          // A safe stop removes propulsion at once (jerk limits bound its increase, not its
          // removal); from there on it ramps at the stop's jerk.
          const double from =
              safe_stop ? std::min(last_propulsion_.value, 0.0) : last_propulsion_.value;
          const double down = safe_stop ? lim.safe_stop_jerk_mps3 : lim.jerk_down_max_mps3;
          ASSERT_GE((p - from) / kDt, -down - kAccelEps / kDt) << "jerk down";
        }
        last_propulsion_ = {true, p};
      } else if (name == "DBW_BrakeCmd") {
        if (v[idx(CommandQuantity::kBrakeActive)] < 0.5) {
          last_brake_.valid = false;
          continue;
        }
        const double b = v[idx(CommandQuantity::kBrakeDecel)];
        ASSERT_GE(b, -kAccelEps);
        const double from_accel = lim.propulsion_min_mps2 - lim.accel_min_mps2;
        ASSERT_LE(b, std::max(lim.brake_decel_max_mps2, from_accel) + kAccelEps);
        if (last_brake_.valid) {
          // 20 ms between brake frames; either demand may drive it.
          const double per_s = std::max({lim.brake_rate_max_mps3, lim.jerk_down_max_mps3,
                                         lim.jerk_up_max_mps3, lim.safe_stop_jerk_mps3});
          ASSERT_LE(std::abs(b - last_brake_.value), per_s * 2 * kDt + kAccelEps);
        }
        last_brake_ = {true, b};
      }
    }
    ASSERT_TRUE(steer_seen) << "the 10 ms steering message must go out every step";
  }

  SafetyProfile profile_;
  ProfileEncoder encoder_;
  ProfileCommandDecoder command_decoder_;
  CommandFrameDecoder ecu_;
  ReportFrameEncoder reports_;
  FeedbackDecoder feedback_;
  safety::Config config_;
  std::vector<std::uint64_t> report_counters_;
  std::vector<int> last_counter_;
  std::vector<safety::RxEvent> events_;
  std::vector<safety::Request> requests_;
  Last last_steer_, last_propulsion_, last_brake_;
  safety::TimeNs now_ns_ = safety::kSecond;
  std::uint64_t sequence_ = 0;
  std::uint64_t frames_ = 0, enabled_frames_ = 0, steps_ = 0, engaged_steps_ = 0,
                safe_stop_steps_ = 0, clamped_steer_ = 0;
};

TEST(VehicleProperty, EveryEmittedFrameIsWhitelistedAndInsideTheEnvelope) {
  PropertyHarness harness;
  std::mt19937_64 rng(20261213);
  const auto streams = stream_count();
  for (std::uint64_t s = 0; s < streams; ++s) {
    harness.run_stream(rng);
    if (HasFailure()) {
      ADD_FAILURE() << "stream " << s << " (seed 20261213)";
      return;
    }
  }
  RecordProperty("streams", std::to_string(streams));
  RecordProperty("frames", std::to_string(harness.frames()));
  // The test only means something if the core really engaged and actuated.
  EXPECT_GT(harness.engaged_steps(), harness.steps() / 3) << "core rarely engaged";
  EXPECT_GT(harness.safe_stop_steps(), 0U);
  EXPECT_GT(harness.enabled_frames(), harness.frames() / 10);
  EXPECT_GT(harness.clamped_steer(), 0U);
  std::printf("%llu streams, %llu steps (%llu engaged, %llu safe-stop), %llu frames checked\n",
              static_cast<unsigned long long>(streams),
              static_cast<unsigned long long>(harness.steps()),
              static_cast<unsigned long long>(harness.engaged_steps()),
              static_cast<unsigned long long>(harness.safe_stop_steps()),
              static_cast<unsigned long long>(harness.frames()));
}

}  // namespace
}  // namespace zeus::vehicle
