// The pure safety core: step(config, state, inputs, now) -> {state', outputs}.
// No I/O, no clocks, no threads, no globals, no allocation: same inputs, same outputs.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "zeus/dbc/can_frame.hpp"
#include "zeus/dbc/result.hpp"
#include "zeus/hal/health.hpp"
#include "zeus/safety/actuation.hpp"
#include "zeus/safety/command.hpp"
#include "zeus/safety/diagnostics.hpp"
#include "zeus/safety/feedback.hpp"
#include "zeus/safety/fixed_vector.hpp"
#include "zeus/safety/frame_check.hpp"
#include "zeus/safety/limits.hpp"
#include "zeus/safety/transitions.hpp"
#include "zeus/safety/types.hpp"

namespace zeus::safety {

constexpr std::size_t kMaxTxFramesPerStep = 16;
constexpr std::size_t kMaxRequestsPerStep = 8;
constexpr std::size_t kMaxHealthRules = 8;
constexpr std::size_t kMaxTxMessages = 16;  // TX whitelist entries

struct Config {
  Limits limits;
  TimeNs period_ns = 10 * kMillisecond;     // nominal step period; rates use min(actual, this)
  std::vector<RxMessage> rx;                // feedback messages checked (<= kMaxRxMessages)
  std::vector<TxMessage> tx_whitelist;      // the only frames step() lets out (<= kMaxTxMessages)
  const CommandEncoder* encoder = nullptr;  // not owned; nullptr = no frames (pure-logic use)
  // Not owned. Reads every emitted frame back; required with an encoder (a frame it cannot
  // decode, or that differs from the actuation, is dropped and FAULTs: Fault::kTxMismatch).
  const CommandDecoder* decoder = nullptr;
};

// First problem in a config, naming the field and value ("limits.accel_max_mps2: -1 ..."), or
// ok when usable. Loaders turn the error into their file:line error.
dbc::Result<void> validate(const Config& config);

// Everything that arrived since the previous step. Spans are read during step() only.
struct Inputs {
  std::optional<Command> command;  // newest command, if one arrived
  std::span<const Request>
      requests;  // in arrival order; beyond kMaxRequestsPerStep: ignored, counted
  std::optional<VehicleReport> report;              // newest decoded report, if one arrived
  std::span<const RxEvent> rx_events;               // every feedback frame, in arrival order
  std::span<const zeus::hal::DriverHealth> health;  // latest health of (some) drivers
  std::uint32_t deadline_overruns = 0;              // control-loop deadlines missed since last step
  std::uint64_t lease = 0;  // the lease in force (0 = none); see Command::lease
  // Frames received since the last step carrying one of our own TX ids: another node sends
  // them (panda's relay-malfunction check). Any -> FAULT.
  std::uint32_t foreign_frames = 0;
  std::uint32_t foreign_id = 0;  // the first such id, for the report
  BusHealth bus_health = BusHealth::kOk;
  std::optional<double> reference_speed_mps;  // an independent speed (GNSS), when fresh
};

struct RxTrack {
  bool seen = false;
  bool lagging = false;
  TimeNs last_ns = 0;
  std::uint32_t last_counter = 0;
};

// When a whitelisted message last left (for TxMessage::min_interval_ns).
struct TxTrack {
  bool sent = false;
  TimeNs last_ns = 0;
};

// Sensors are dead until their driver reports otherwise.
constexpr std::array<zeus::hal::HealthStatus, kMaxHealthRules> all_dead() {
  std::array<zeus::hal::HealthStatus, kMaxHealthRules> out{};
  out.fill(zeus::hal::HealthStatus::kDead);
  return out;
}

struct State {
  Mode mode = Mode::kStandby;
  FaultSet latched;  // why we are in FAULT; cleared by an accepted reset
  bool started = false;
  TimeNs last_step_ns = 0;
  std::uint64_t cycle = 0;
  Actuation last_sent;                       // rate limits are relative to this
  std::optional<Command> last_command;       // newest accepted command
  std::optional<VehicleReport> report;       // newest report
  std::array<RxTrack, kMaxRxMessages> rx{};  // per Config::rx
  std::array<zeus::hal::HealthStatus, kMaxHealthRules> health = all_dead();  // per health_rules
  bool standstill = false;
  TimeNs standstill_since_ns = 0;
  Counters counters;
  std::array<TxTrack, kMaxTxMessages> tx{};  // per Config::tx_whitelist
  // The friction brake of the newest frame that carried one: what the ECU holds between brake
  // frames (a gear shift may start only while it is at the hold value).
  double brake_on_bus_mps2 = 0.0;
  // The highest speed the car can plausibly have (see Outputs::plausible_speed_mps).
  double plausible_speed_mps = 0.0;
  std::optional<TimeNs> ecu_enable_mismatch_since_ns;  // ECU enable != ours since
  std::optional<TimeNs> speed_mismatch_since_ns;       // vehicle vs wheel speed apart since
  std::optional<std::uint32_t> foreign_id;  // first foreign sender's id since the last reset
};

struct Outputs {
  Actuation actuation;
  FixedVector<dbc::CanFrame, kMaxTxFramesPerStep> frames;  // to send now, all whitelisted
  FixedVector<RequestReply, kMaxRequestsPerStep> replies;
  FixedVector<ClampEvent, kBoundCount> clamps;
  std::optional<CommandRejection> rejected;
  FaultSet faults;  // detected this step (State::latched holds the latched ones)
  std::optional<Transition> transition;  // the last mode change this step, if any
  HealthReaction health_reaction = HealthReaction::kIgnore;  // worst active reaction
  int health_rule = -1;        // index in Limits::health_rules of that reaction, or -1
  TimeNs command_age_ns = -1;  // age of the newest accepted command, -1 = none yet
  bool command_fresh = false;  // age <= Limits::command_timeout_ns
  bool override_active = false;
  bool feedback_complete = false;  // a report decoded, every report message heard (arm needs it)
  TimeNs standstill_ns = 0;        // how long at standstill (SAFE_STOP Park timer), 0 = moving
  // Every speed-dependent bound, guard and standstill uses this: the largest of |vehicle
  // speed|, |wheel speeds|, |reference speed| and the previous value minus
  // plausible_decel_mps2 * dt (one forged low speed cannot open the envelope).
  double plausible_speed_mps = 0.0;
  BusHealth bus_health = BusHealth::kOk;  // as reported; passive or bus-off faults
  std::uint32_t foreign_frames = 0;       // Inputs::foreign_frames (any faults)
};

struct StepResult {
  State state;
  Outputs outputs;
};

StepResult step(const Config& config, const State& state, const Inputs& inputs, TimeNs now_ns);

}  // namespace zeus::safety
