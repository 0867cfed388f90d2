// step() allocates nothing with the real profiles' encoder and TX decoder in it (the decode
// check runs inside the step): a counting global operator new (this binary only) around it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "test_util.hpp"
#include "zeus/safety/core.hpp"
#include "zeus/testing/counting_new.hpp"
#include "zeus/vehicle/ecu.hpp"
#include "zeus/vehicle_adapter/decoder.hpp"
#include "zeus/vehicle_adapter/encoder.hpp"
#include "zeus/vehicle_adapter/tx_decoder.hpp"

namespace zeus::vehicle {
namespace {

using vehicle_adapter::FeedbackDecoder;
using vehicle_adapter::ProfileCommandDecoder;
using vehicle_adapter::ProfileEncoder;

constexpr safety::TimeNs kPeriod = 10 * safety::kMillisecond;

// Arms, engages and steers a profile for `steps` steps; returns the allocations inside step().
std::size_t allocations_in_step(const vehicle_adapter::SafetyProfile& profile, int steps) {
  auto encoder = std::move(ProfileEncoder::create(profile, kPeriod)).value();
  const ProfileCommandDecoder command_decoder(profile.car);
  ReportFrameEncoder reports(profile.car);
  FeedbackDecoder feedback(profile.car);
  safety::Config config = profile.core_config(10 * safety::kMillisecond);
  config.encoder = &encoder;
  config.decoder = &command_decoder;
  EXPECT_TRUE(safety::validate(config).ok());
  safety::State state;
  std::vector<std::uint64_t> counters(profile.car.reports.size(), 0);
  std::vector<safety::RxEvent> events;
  events.reserve(profile.car.reports.size());
  std::vector<safety::Request> requests;
  requests.reserve(2);
  std::size_t counted = 0;
  safety::TimeNs now = safety::kSecond;
  for (int k = 0; k < steps; ++k) {
    now += kPeriod;
    ReportValues v{};
    v[static_cast<std::size_t>(ReportQuantity::kGear)] = 4.0;
    v[static_cast<std::size_t>(ReportQuantity::kSteerAngle)] = 0.01 * std::sin(k * 0.1);
    v[static_cast<std::size_t>(ReportQuantity::kDbwEnabled)] = k > 3 ? 1.0 : 0.0;
    events.clear();
    for (std::size_t i = 0; i < profile.car.reports.size(); ++i) {
      if (auto e = feedback.decode(reports.encode(i, v, 0, counters[i]++), now)) {
        events.push_back(*e);
      }
    }
    requests.clear();
    if (k == 2) requests.push_back(safety::Request::kArm);
    if (k == 3) requests.push_back(safety::Request::kEngage);
    safety::Inputs inputs;
    inputs.report = feedback.report();
    inputs.rx_events = events;
    inputs.requests = requests;
    safety::Command command;
    command.stamp_ns = now;
    command.steer_angle_rad = 0.2 * std::sin(k * 0.05);
    command.accel_mps2 = std::cos(k * 0.03) - 0.5;
    inputs.command = command;
    const std::size_t before = zeus::testing::allocations();
    const safety::StepResult result = safety::step(config, state, inputs, now);
    counted += zeus::testing::allocations() - before;
    state = result.state;
    EXPECT_FALSE(result.outputs.faults.any()) << k;
  }
  EXPECT_EQ(state.mode, safety::Mode::kEngaged);
  return counted;
}

TEST(StepAllocations, ZeusDbwStepAllocatesNothing) {
  const auto profile = testing::load_or_die(testing::zeus_dbw_yaml());
  EXPECT_EQ(allocations_in_step(profile, 300), 0U);
  // The counter itself works.
  const std::size_t mark = zeus::testing::allocations();
  auto* p = new std::vector<int>(4);
  delete p;
  EXPECT_GT(zeus::testing::allocations(), mark);
}

TEST(StepAllocations, GmStepAllocatesNothing) {
  if (!std::filesystem::exists(testing::gm_dbc())) {
    GTEST_SKIP() << "opendbc GM DBC not found at " << testing::gm_dbc();
  }
  LoadOptions options;
  options.dbc_override = testing::gm_dbc();
  EXPECT_EQ(allocations_in_step(testing::load_or_die(testing::gm_yaml(), options), 300), 0U);
}

}  // namespace
}  // namespace zeus::vehicle
