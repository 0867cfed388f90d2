// Every mode x every event, through step(), against a table written out independently of
// kTransitions; then every guard that can refuse a legal edge.
#include <gtest/gtest.h>

#include <array>
#include <optional>

#include "rig.hpp"

namespace zeus::safety::test {
namespace {

constexpr auto S = Mode::kStandby;
constexpr auto A = Mode::kArmed;
constexpr auto E = Mode::kEngaged;
constexpr auto X = Mode::kSafeStop;
constexpr auto F = Mode::kFault;
constexpr std::optional<Mode> _ = std::nullopt;

// Rows: from-mode. Columns: arm disarm engage disengage reset estop
//                            fault override timeout health_stop stop_complete
constexpr std::array<std::array<std::optional<Mode>, kEventCount>, kModeCount> kExpected{{
    /* STANDBY   */ {A, _, _, _, _, F, F, _, _, _, _},
    /* ARMED     */ {_, S, E, _, _, F, F, S, _, _, _},
    /* ENGAGED   */ {_, _, _, X, _, X, F, S, X, X, _},
    /* SAFE_STOP */ {_, _, _, _, _, X, F, S, _, _, S},
    /* FAULT     */ {_, _, _, _, S, _, _, _, _, _, _},
}};

TEST(Transitions, TableMatchesTheDocumentedOne) {
  for (int m = 0; m < kModeCount; ++m) {
    for (int e = 0; e < kEventCount; ++e) {
      EXPECT_EQ(next_mode(static_cast<Mode>(m), static_cast<Event>(e)), kExpected[m][e])
          << to_string(static_cast<Mode>(m)) << " + " << to_string(static_cast<Event>(e));
    }
  }
}

// A rig with one health rule so the health event can be produced.
Rig health_rig() {
  Rig rig;
  rig.config.limits.health_rules = {{"gnss", HealthReaction::kSafeStop}};
  rig.health = {health_of("gnss", zeus::hal::HealthStatus::kOk)};
  return rig;
}

void reach(Rig& rig, Mode mode) {
  switch (mode) {
    case Mode::kStandby:
      rig.tick();
      break;
    case Mode::kArmed:
      rig.to_armed();
      break;
    case Mode::kEngaged:
      rig.to_engaged();
      break;
    case Mode::kSafeStop:
      rig.to_safe_stop();
      break;
    case Mode::kFault:
      rig.to_fault();
      break;
  }
  ASSERT_EQ(rig.mode(), mode);
}

void trigger(Rig& rig, Event event) {
  switch (event) {
    case Event::kArm:
      rig.tick(rig.current(), {Request::kArm});
      break;
    case Event::kDisarm:
      rig.tick(rig.current(), {Request::kDisarm});
      break;
    case Event::kEngage:
      rig.tick(rig.current(), {Request::kEngage});
      break;
    case Event::kDisengage:
      rig.tick(rig.current(), {Request::kDisengage});
      break;
    case Event::kReset:
      rig.tick(rig.current(), {Request::kReset});
      break;
    case Event::kEstop:
      rig.tick(rig.current(), {Request::kEstop});
      break;
    case Event::kFaultDetected:
      rig.extra_events.push_back({1, rig.now_ns + kPeriod, 0, false});
      rig.tick(rig.current());
      break;
    case Event::kOverride:
      rig.report.driver_torque_nm = 10.0;
      rig.tick(rig.current());
      break;
    case Event::kCommandTimeout:
      rig.tick(std::nullopt, {}, 150 * kMillisecond);
      break;
    case Event::kHealthSafeStop:
      rig.health[0].status = zeus::hal::HealthStatus::kDead;
      rig.tick(rig.current());
      break;
    case Event::kStopComplete: {
      // Hold at standstill until Park is requested, then the car reports Park.
      for (int i = 0; i < 400 && rig.out.actuation.gear != Gear::kPark; ++i) rig.tick();
      rig.report.gear = Gear::kPark;
      rig.tick();
      break;
    }
  }
}

class EveryEvent : public ::testing::TestWithParam<int> {};

TEST_P(EveryEvent, FromEveryModeThroughStep) {
  const auto from = static_cast<Mode>(GetParam());
  for (int e = 0; e < kEventCount; ++e) {
    const auto event = static_cast<Event>(e);
    SCOPED_TRACE(std::string(to_string(from)) + " + " + to_string(event));
    if (from != Mode::kSafeStop && event == Event::kStopComplete) continue;  // needs a stop
    Rig rig = health_rig();
    reach(rig, from);
    trigger(rig, event);
    const Mode expected = kExpected[static_cast<int>(from)][e].value_or(from);
    EXPECT_EQ(rig.mode(), expected);
    if (e <= static_cast<int>(Event::kEstop)) {
      ASSERT_EQ(rig.out.replies.size(), 1u);
      EXPECT_EQ(rig.reply().accepted, kExpected[static_cast<int>(from)][e].has_value());
      EXPECT_EQ(rig.reply().mode_after, expected);
      if (!rig.reply().accepted) {
        EXPECT_EQ(rig.reply().reason, Refusal::kNotAllowedInMode);
      }
    }
    if (expected != from) {
      ASSERT_TRUE(rig.out.transition.has_value());
      EXPECT_EQ(rig.out.transition->from, from);
      EXPECT_EQ(rig.out.transition->to, expected);
    }
    const bool actuating = expected == Mode::kEngaged || expected == Mode::kSafeStop;
    EXPECT_EQ(rig.out.actuation.enable, actuating);
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, EveryEvent, ::testing::Range(0, kModeCount),
                         [](const auto& p) { return to_string(static_cast<Mode>(p.param)); });

TEST(Transitions, SafeStopCompletesToStandbyInPark) {
  Rig rig;
  reach(rig, Mode::kSafeStop);
  trigger(rig, Event::kStopComplete);
  EXPECT_EQ(rig.mode(), Mode::kStandby);
  EXPECT_EQ(rig.out.transition->event, Event::kStopComplete);
}

TEST(Guards, ArmNeedsFeedbackFromEveryMessage) {
  Rig rig;
  rig.send_report = false;
  rig.tick(std::nullopt, {Request::kArm});
  EXPECT_EQ(rig.reply().reason, Refusal::kNoFeedback);
  EXPECT_FALSE(rig.out.feedback_complete);
  Rig partial;
  partial.config.rx.push_back({"never_sent", kPeriod, 0, false});
  partial.fed_messages = 3;
  partial.tick(std::nullopt, {Request::kArm});
  EXPECT_FALSE(partial.reply().accepted);
  EXPECT_EQ(partial.reply().reason, Refusal::kNoFeedback);
  EXPECT_FALSE(partial.out.feedback_complete);
  EXPECT_EQ(partial.mode(), Mode::kStandby);
  Rig complete;
  complete.tick(std::nullopt, {Request::kArm});
  EXPECT_TRUE(complete.out.feedback_complete);
  EXPECT_TRUE(complete.reply().accepted);
}

TEST(Guards, ArmRefusedDuringOverride) {
  Rig rig;
  rig.report.brake_pedal = 0.5;
  rig.tick(std::nullopt, {Request::kArm});
  EXPECT_EQ(rig.reply().reason, Refusal::kOverrideActive);
  EXPECT_EQ(rig.state.counters.requests_refused, 1u);
}

TEST(Guards, ArmAndEngageRefusedWhileASafeStopSensorIsDown) {
  Rig rig = health_rig();
  rig.health[0].status = zeus::hal::HealthStatus::kStale;
  rig.tick(std::nullopt, {Request::kArm});
  EXPECT_EQ(rig.reply().reason, Refusal::kHealth);
  Rig armed = health_rig();
  armed.to_armed();
  armed.health[0].status = zeus::hal::HealthStatus::kDead;
  armed.tick(armed.current(), {Request::kEngage});
  EXPECT_EQ(armed.reply().reason, Refusal::kHealth);
  EXPECT_EQ(armed.mode(), Mode::kArmed);
}

TEST(Guards, EngageNeedsAFreshCommand) {
  Rig rig;
  rig.to_armed();
  rig.tick(std::nullopt, {Request::kEngage});
  EXPECT_EQ(rig.reply().reason, Refusal::kNoFreshCommand);
  rig.tick(rig.current());
  rig.tick(std::nullopt, {}, 100 * kMillisecond);
  rig.tick(std::nullopt, {Request::kEngage}, 1);  // 100 ms + 1 ns old
  EXPECT_EQ(rig.reply().reason, Refusal::kNoFreshCommand);
}

TEST(Guards, EngageRefusedAboveTheSpeedCap) {
  Rig rig;
  rig.to_armed();
  rig.report.speed_mps = rig.config.limits.speed_max_mps + 0.01;
  rig.tick(rig.current(), {Request::kEngage});
  EXPECT_EQ(rig.reply().reason, Refusal::kOverspeed);
  rig.report.speed_mps = rig.config.limits.speed_max_mps;
  rig.tick(rig.current(), {Request::kEngage});
  EXPECT_TRUE(rig.reply().accepted);
}

TEST(Guards, EngageRefusedWithSteeringOutsideTheEnvelope) {
  Rig rig;
  rig.to_armed();
  rig.report.steer_angle_rad = -(rig.config.limits.steer_angle_max_rad + 0.01);
  rig.tick(rig.current(), {Request::kEngage});
  EXPECT_EQ(rig.reply().reason, Refusal::kSteerOutsideEnvelope);
  rig.report.speed_mps = 20.0;  // lateral-acceleration bound is tighter than the angle now
  rig.report.steer_angle_rad = 1.0;
  rig.tick(rig.current(), {Request::kEngage});
  EXPECT_EQ(rig.reply().reason, Refusal::kSteerOutsideEnvelope);
}

TEST(Guards, ResetRefusedWhileTheEcuFaultsOrFeedbackLags) {
  Rig rig;
  rig.report.dbw_fault = true;
  rig.tick();
  EXPECT_EQ(rig.mode(), Mode::kFault);
  EXPECT_TRUE(rig.state.latched.has(Fault::kEcuFault));
  rig.tick(std::nullopt, {Request::kReset});
  EXPECT_EQ(rig.reply().reason, Refusal::kEcuFault);
  rig.report.dbw_fault = false;
  rig.tick();
  rig.feedback_silent = true;
  rig.tick(std::nullopt, {}, 200 * kMillisecond);
  rig.tick(std::nullopt, {Request::kReset});
  EXPECT_EQ(rig.reply().reason, Refusal::kFeedbackFault);
  EXPECT_EQ(rig.mode(), Mode::kFault);
  rig.feedback_silent = false;
  rig.tick(std::nullopt, {Request::kReset});
  EXPECT_TRUE(rig.reply().accepted);
  EXPECT_EQ(rig.mode(), Mode::kStandby);
  EXPECT_FALSE(rig.state.latched.any());
}

TEST(Guards, ResetWithoutAnyReportIsAllowed) {
  Config config = make_config(nullptr);
  const RxEvent unknown{42, kSecond, 0, true};
  Inputs in;
  in.rx_events = {&unknown, 1};
  State state = step(config, State{}, in, kSecond).state;
  ASSERT_EQ(state.mode, Mode::kFault);
  const Request reset = Request::kReset;
  Inputs again;
  again.requests = {&reset, 1};
  const StepResult r = step(config, state, again, kSecond + kPeriod);
  EXPECT_TRUE(r.outputs.replies[0].accepted);
  EXPECT_EQ(r.state.mode, Mode::kStandby);
}

TEST(Guards, EstopWhileNotActuatingLatchesAFault) {
  Rig rig;
  rig.to_armed();
  rig.tick(std::nullopt, {Request::kEstop});
  EXPECT_EQ(rig.mode(), Mode::kFault);
  EXPECT_TRUE(rig.state.latched.has(Fault::kEstop));
  rig.tick(std::nullopt, {Request::kArm});
  EXPECT_EQ(rig.reply().reason, Refusal::kNotAllowedInMode);
  rig.tick(std::nullopt, {Request::kReset});
  EXPECT_EQ(rig.mode(), Mode::kStandby);
}

TEST(Guards, UnknownRequestIsRefused) {
  for (const int code : {0, 7, 77}) {  // 0: no request (a zeroed wire sample)
    Rig rig;
    rig.tick(std::nullopt, {static_cast<Request>(code)});
    EXPECT_FALSE(rig.reply().accepted) << code;
    EXPECT_EQ(rig.reply().reason, Refusal::kNotAllowedInMode) << code;
    EXPECT_EQ(rig.mode(), Mode::kStandby) << code;
  }
}

TEST(Guards, RequestsAreHandledInOrder) {
  Rig rig;
  rig.tick();
  rig.tick(rig.current(), {Request::kArm, Request::kEngage, Request::kDisengage});
  ASSERT_EQ(rig.out.replies.size(), 3u);
  EXPECT_EQ(rig.out.replies[0].mode_after, Mode::kArmed);
  EXPECT_EQ(rig.out.replies[1].mode_after, Mode::kEngaged);
  EXPECT_EQ(rig.out.replies[2].mode_after, Mode::kSafeStop);
  EXPECT_EQ(rig.mode(), Mode::kSafeStop);
}

}  // namespace
}  // namespace zeus::safety::test
