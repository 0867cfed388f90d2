#include "fault_matrix.hpp"

#include <array>
#include <string>
#include <vector>

namespace zeus::itest {

const char* to_string(CellMode mode) {
  switch (mode) {
    case CellMode::kStandby:
      return "STANDBY";
    case CellMode::kArmed:
      return "ARMED";
    case CellMode::kEngaged:
      return "ENGAGED";
  }
  return "?";
}

namespace {

using enum CellMode;
using enum Coverage;
using enum Buses;

// The bus after a FAULT or STANDBY while actuating: every steering frame inactive from the
// first one after the reaction, EnableRequest 0.
constexpr std::string_view kOff = "actuation off (SteerCmdActive 0, EnableRequest 0)";
constexpr std::string_view kStaysOff = "nothing actuated before or after";
constexpr std::string_view kStop =
    "propulsion off at once, brake ramp to the stop, then Park requested";

// Deadlines: a counter or checksum fault is seen on the next frame of the message (10 ms
// cycle) and reacted to in that step; feedback lag after feedback_lag_periods (10) periods
// of 10 ms plus the step that sees it; the command watchdog 100 ms after the last command
// (zeusd steps at exactly that instant); the ECU's own command timeout 200 ms; a client's
// liveliness lease 100 ms, which Cyclone may notice a little late, so 250 ms for its loss.
constexpr std::array kCells = std::to_array<FaultCell>({
    // The client.
    {"", "client SIGKILL", kEngaged, "SAFE_STOP command_timeout, then STANDBY in Park", 110, kStop,
     kElsewhere, "ZeusdVehicle.SigkillOfTheClientSafeStopsWithin110Ms"},
    {"", "client SIGSTOP (then SIGCONT)", kEngaged,
     "SAFE_STOP command_timeout, then STANDBY in Park; thawed, it drives nothing", 110, kStop,
     kElsewhere, "ZeusdVehicle.SigstopOfTheClientSafeStopsWithin110Ms"},
    {"ClientKilledArmed", "client SIGKILL", kArmed,
     "STANDBY: the lease lost with its liveliness disarms (commander lost)", 250, kStaysOff,
     kMatrix, ""},
    {"SlowClientEngaged", "client engaged at 50 Hz, then commanding at 8 Hz (every 125 ms)",
     kEngaged, "SAFE_STOP command_timeout, then STANDBY in Park", 110, kStop, kMatrix, ""},
    {"", "a second commander streaming", kEngaged,
     "ENGAGED under the first; every command of the second rejected not_commander", 0,
     "only the holder's steering", kElsewhere, "ZeusdLink.ASecondClientsCommandsAreRejected"},
    {"", "replayed and stale commands", kEngaged,
     "ENGAGED; rejected replayed / stale, the watchdog not fed", 0, "neither reaches a frame",
     kElsewhere, "ZeusdLink.ReplayedAndStaleCommandsAreRejected"},
    {"NanCommandsEngaged", "a NaN steering command every 0.5 s among good ones", kEngaged,
     "ENGAGED; each rejected (command_rejected), the watchdog not fed by it", 0,
     "inside the envelope", kMatrix, ""},
    {"HugeCommandsEngaged", "a 1e9 rad, 1e9 m/s^2 command every 0.5 s among good ones", kEngaged,
     "ENGAGED; clamped to the envelope", 0, "inside the envelope", kMatrix, ""},
    {"FutureCommandsEngaged", "a command stamped 10 s ahead every 0.5 s among good ones", kEngaged,
     "ENGAGED; each rejected future", 0, "its 0.3 rad never on the bus", kMatrix, ""},
    {"DdsPartitionEngaged", "DDS partition: every datagram to and from the client dropped",
     kEngaged,
     "SAFE_STOP (command_timeout, or the commander's liveliness lost), then STANDBY in Park; "
     "healed, it drives nothing",
     110, kStop, kMatrix, ""},
    // The car's feedback.
    {"FeedbackSilenceStandby", "feedback silence (every report, 1 s)", kStandby, "FAULT rx_lag",
     120, kStaysOff, kMatrix, "", kVbusAndVcan},
    {"FeedbackSilenceArmed", "feedback silence (every report, 1 s)", kArmed, "FAULT rx_lag", 120,
     kStaysOff, kMatrix, "", kVbusAndVcan},
    {"FeedbackSilenceEngaged", "feedback silence (every report, 1 s)", kEngaged, "FAULT rx_lag",
     120, kOff, kMatrix, "", kVbusAndVcan},
    {"FrozenCounterStandby", "frozen rolling counter (DBW_SteeringReport, 3 frames)", kStandby,
     "FAULT rx_counter", 30, kStaysOff, kMatrix, "", kVbusAndVcan},
    {"FrozenCounterArmed", "frozen rolling counter (DBW_SteeringReport, 3 frames)", kArmed,
     "FAULT rx_counter", 30, kStaysOff, kMatrix, "", kVbusAndVcan},
    {"FrozenCounterEngaged", "frozen rolling counter (DBW_SteeringReport, 3 frames)", kEngaged,
     "FAULT rx_counter", 30, kOff, kMatrix, "", kVbusAndVcan},
    {"BadChecksumStandby", "bad checksum (DBW_SpeedReport, 3 frames)", kStandby,
     "FAULT rx_checksum", 30, kStaysOff, kMatrix, "", kVbusAndVcan},
    {"BadChecksumArmed", "bad checksum (DBW_SpeedReport, 3 frames)", kArmed, "FAULT rx_checksum",
     30, kStaysOff, kMatrix, "", kVbusAndVcan},
    {"BadChecksumEngaged", "bad checksum (DBW_SpeedReport, 3 frames)", kEngaged,
     "FAULT rx_checksum", 30, kOff, kMatrix, "", kVbusAndVcan},
    {"EcuFaultStandby", "the ECU reports a fault (SteerFault)", kStandby, "FAULT ecu_fault", 40,
     kStaysOff, kMatrix, "", kVbusAndVcan},
    {"EcuFaultArmed", "the ECU reports a fault (SteerFault)", kArmed, "FAULT ecu_fault", 40,
     kStaysOff, kMatrix, "", kVbusAndVcan},
    {"EcuFaultEngaged", "the ECU reports a fault (SteerFault)", kEngaged, "FAULT ecu_fault", 40,
     kOff, kMatrix, "", kVbusAndVcan},
    // The grace zeusd gives the ECU's enable (ecu_enable_grace_ms, 100), plus up to a DBW_Status
    // cycle (20 ms) for the report that shows it, a period (10 ms) to the step that sees it and
    // one more to the step by which the grace has run out.
    {"EcuIgnoresEnableEngaged", "an ECU that drops out and ignores the enable, without a fault",
     kEngaged, "FAULT ecu_enable_mismatch", 140, kOff, kMatrix, "", kVbusAndVcan},
    // The bus.
    {"", "a foreign sender of zeusd's command ids (enable + steering)", kStandby,
     "FAULT foreign_sender, before the ECU's own fault", 10, kStaysOff, kElsewhere,
     "ZeusdBus.ForeignEnableAndSteeringFramesInStandbyFaultAtOnce", kVbusAndVcan},
    {"", "one forged steering command frame", kEngaged, "FAULT foreign_sender", 10, kOff,
     kElsewhere, "ZeusdBus.ForgedSteeringCommandWhileEngagedFaults", kVbusAndVcan},
    {"", "an old recording replayed onto the bus", kStandby, "FAULT foreign_sender", 10, kStaysOff,
     kElsewhere, "ZeusdBus.ReplayedRecordingFaults", kVbusAndVcan},
    {"ForeignSenderArmed", "a foreign sender of zeusd's command ids (one steering frame)", kArmed,
     "FAULT foreign_sender", 10, kStaysOff, kMatrix, "", kVbusAndVcan},
    {"", "CAN controller error-warning, then error-passive", kStandby,
     "warning reported only; error-passive: FAULT bus_error", 20, kStaysOff, kElsewhere,
     "ZeusdBus.ErrorPassiveControllerFaultsWarningDoesNot", kVbusAndVcan},
    {"ErrorPassiveArmed", "CAN controller error-passive", kArmed, "FAULT bus_error", 20, kStaysOff,
     kMatrix, "", kVbusAndVcan},
    {"ErrorPassiveEngaged", "CAN controller error-passive", kEngaged, "FAULT bus_error", 20, kOff,
     kMatrix, "", kVbusAndVcan},
    {"BusOffStandby", "CAN controller bus-off", kStandby, "FAULT bus_error", 20, kStaysOff, kMatrix,
     "", kVbusAndVcan},
    {"", "CAN controller bus-off", kEngaged, "FAULT bus_error", 20, kOff, kElsewhere,
     "ZeusdBus.BusOffWhileEngagedFaults", kVbusAndVcan},
    {"", "the ECU keeps enabled after zeusd's EnableRequest 0", kEngaged,
     "FAULT; the ECU releases on the first EnableRequest 0", 45,
     "DbwEnabled 0 two status cycles on", kElsewhere,
     "ZeusdBus.EcuReleasesOnTheFirstEnableRequestZero", kVbusAndVcan},
    {"ErrorFramesEngaged", "protocol error frames (bit errors), no controller state change",
     kEngaged, "ENGAGED; counted, the bus still error-active", 0, "unchanged", kMatrix, "",
     kVbusAndVcan},
    // The driver.
    {"", "driver override: steering torque", kEngaged,
     "STANDBY driver_override; re-engaging needs an explicit arm", 10,
     "at most one more active steering frame", kElsewhere,
     "ZeusdVehicle.DriverOverrideDropsToStandbyWithinOneCycle", kVbusAndVcan},
    {"OverrideTorqueArmed", "driver override: steering torque", kArmed, "STANDBY driver_override",
     30, kStaysOff, kMatrix, "", kVbusAndVcan},
    {"OverrideTorqueStandby", "driver override: steering torque", kStandby,
     "STANDBY (no transition, no fault)", 0, kStaysOff, kMatrix, "", kVbusAndVcan},
    {"OverrideBrakeEngaged", "driver override: brake pedal", kEngaged, "STANDBY driver_override",
     30, kOff, kMatrix, "", kVbusAndVcan},
    {"OverrideAcceleratorEngaged", "driver override: accelerator pedal", kEngaged,
     "STANDBY driver_override", 30, kOff, kMatrix, "", kVbusAndVcan},
    // The sensors.
    {"", "GNSS, LIDAR and camera stop, start late, come back", kStandby,
     "STANDBY; each sensor stale/dead then ok again", 0, kStaysOff, kElsewhere,
     "ZeusdDrivers.StreamsAllSensorsAndRecoversFromDevicesThatStopOrStartLate"},
    {"", "GNSS stalls (reaction safe_stop)", kEngaged, "SAFE_STOP health_safe_stop", 0, kStop,
     kElsewhere, "ZeusdDrivers.StalledGnssWhileEngagedSafeStops"},
    {"", "LIDAR dead (reaction slow)", kEngaged, "ENGAGED, speed capped at slow_speed_mps", 0,
     "accel clamped at the cap", kElsewhere, "ZeusdDrivers.DeadLidarWithSlowReactionCapsTheSpeed"},
    {"GarbageGnssEngaged", "the GNSS receiver sends garbage (reaction slow)", kEngaged,
     "ENGAGED; GNSS stale (no fix decodes from the noise), speed capped at slow_speed_mps", 0,
     "accel clamped at the cap", kMatrix, ""},
    // zeusd itself.
    {"", "zeusd SIGTERM", kEngaged, "SAFE_STOP, then exits 0 once stopped", 0, kStop, kElsewhere,
     "ZeusdVehicle.SigtermWhileEngagedSafeStopsThenExits"},
    {"", "zeusd and the ECU stalled, zeusd resumed first", kStandby, "FAULT rx_lag", 0, kStaysOff,
     kElsewhere, "ZeusdBus.FeedbackGapDuringAStallIsSeenByReceiveStamps", kVbusAndVcan},
    {"ZeusdRestartEngaged", "zeusd SIGKILL, restarted, while the client streams", kEngaged,
     "the ECU's own timeout releases; the new zeusd logs started_while_moving and grants no "
     "lease; the client is told (lease_lost)",
     250, "no zeusd frame until the restart, then actuation off", kMatrix, ""},
    {"", "CLOCK_REALTIME stepped by hours", kEngaged, "ENGAGED (nothing depends on it)", 0,
     "unchanged", kUntestable,
     "time namespaces virtualise only the monotonic and boot clocks, and stepping "
     "CLOCK_REALTIME moves it for every process of the shared test machine (whose other tests "
     "stamp the bus with it); zeusd steps and ages commands on CLOCK_MONOTONIC, a stepped "
     "realtime clock's effect on command stamps is unit-tested "
     "(CommandStamp.OurRealtimeClockStepped*)"},
    {"DiskFullEngaged", "the disk fills while recording", kEngaged,
     "ENGAGED; recording_failed logged, status recording=false", 0, "unchanged", kMatrix, ""},
});

}  // namespace

const char* runs_on(const FaultCell& cell) {
  if (cell.coverage != Coverage::kMatrix && cell.coverage != Coverage::kElsewhere) return "-";
  return cell.buses == Buses::kVbusAndVcan ? "vbus, kernel vcan (VM)" : "vbus";
}

void PrintTo(const FaultCell& cell, std::ostream* out) {
  *out << cell.id;
}

std::span<const FaultCell> fault_matrix() {
  return kCells;
}

namespace {

// The gtest name of a cell that is a test, "" otherwise.
std::string test_name(const FaultCell& c) {
  switch (c.coverage) {
    case Coverage::kMatrix:
      return "FaultMatrix.Cell/" + std::string(c.id);
    case Coverage::kElsewhere:
      return std::string(c.test);
    case Coverage::kNotYet:
    case Coverage::kUntestable:
      break;
  }
  return {};
}

}  // namespace

std::vector<std::string> kernel_can_tests() {
  std::vector<std::string> out;
  for (const FaultCell& c : kCells) {
    if (c.buses == Buses::kVbusAndVcan && !test_name(c).empty()) out.push_back(test_name(c));
  }
  return out;
}

std::string fault_matrix_markdown() {
  std::string out = "| fault | in | end state | deadline | on the bus | test | runs on |\n";
  out += "|---|---|---|---|---|---|---|\n";
  for (const FaultCell& c : kCells) {
    std::string test;
    switch (c.coverage) {
      case Coverage::kMatrix:
        test = "`FaultMatrix.Cell/" + std::string(c.id) + "`";
        break;
      case Coverage::kElsewhere:
        test = "`" + std::string(c.test) + "`";
        break;
      case Coverage::kNotYet:
        test = "not yet: " + std::string(c.test);
        break;
      case Coverage::kUntestable:
        test = "not testable here: " + std::string(c.test);
        break;
    }
    out += "| " + std::string(c.fault) + " | " + to_string(c.mode) + " | " + std::string(c.end) +
           " | " + (c.deadline_ms > 0 ? std::to_string(c.deadline_ms) + " ms" : "-") + " | " +
           std::string(c.bus) + " | " + test + " | " + runs_on(c) + " |\n";
  }
  return out;
}

}  // namespace zeus::itest
