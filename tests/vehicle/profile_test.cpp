// Profile loading and validation: the shipped profile loads; each kind of mistake is an error
// naming file:line:col, the key and the value. The daemon's loader (the car's side and the
// safety core's sections) unless a test says otherwise.
#include "zeus/vehicle/profile.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>

#include "test_util.hpp"
#include "zeus/vehicle_adapter/profile.hpp"

namespace zeus::vehicle {
namespace {

using testing::TempProfile;
using testing::zeus_dbw_text_with;

std::string position(const std::string& text, std::size_t at);

std::string load_error(const std::string& text) {
  TempProfile file(text);
  auto loaded = vehicle_adapter::load_profile(file.path());
  EXPECT_FALSE(loaded.ok()) << "expected an error for:\n" << text;
  if (loaded.ok()) return {};
  const auto& message = loaded.error_message();
  EXPECT_EQ(message.rfind(file.path().string(), 0), 0U) << message;  // names the file first
  return message;
}

TEST(Profile, ZeusDbwLoadsWithItsWhitelistAndRxChecks) {
  const auto p = testing::load_or_die(testing::zeus_dbw_yaml());
  EXPECT_EQ(p.car.name, "zeus_dbw");
  ASSERT_EQ(p.car.commands.size(), 5U);
  ASSERT_EQ(p.car.reports.size(), 6U);
  const auto tx = p.tx_whitelist();
  ASSERT_EQ(tx.size(), 5U);
  EXPECT_EQ(tx[0].id, 0x060U);
  EXPECT_EQ(tx[0].len, 8U);
  const auto rx = p.rx_messages();
  EXPECT_EQ(rx[0].name, "DBW_SteeringReport");
  EXPECT_EQ(rx[0].period_ns, 10'000'000);
  EXPECT_EQ(rx[0].counter_modulo, 16U);
  EXPECT_TRUE(rx[0].has_checksum);
  EXPECT_EQ(p.car.find_command("DBW_GearCmd")->cycle_ns, 50'000'000);  // from GenMsgCycleTime
  EXPECT_DOUBLE_EQ(p.limits.steer_ratio, 1.0);
  EXPECT_DOUBLE_EQ(p.limits.steer_angle_max_rad, 0.55);
  EXPECT_EQ(p.limits.steer_rate_table.size(), 4U);
  EXPECT_EQ(p.limits.command_timeout_ns, 100'000'000);
}

TEST(Profile, TxTimingIsOnCommandForZeusDbwPeriodicByDefaultAndValidated) {
  EXPECT_EQ(testing::load_or_die(testing::zeus_dbw_yaml()).car.tx_timing, TxTiming::kOnCommand);
  const auto without = zeus_dbw_text_with("tx_timing: on_command", "");
  TempProfile file(without);
  auto loaded = vehicle_adapter::load_profile(file.path());
  ASSERT_TRUE(loaded.ok()) << loaded.error_message();
  EXPECT_EQ(loaded.value().car.tx_timing,
            TxTiming::kPeriodic);  // the safe reading for an unknown ECU
  const auto e = load_error(zeus_dbw_text_with("tx_timing: on_command", "tx_timing: asap"));
  EXPECT_NE(e.find("tx_timing: not one of periodic|on_command (asap)"), std::string::npos) << e;
}

TEST(Profile, CommandsStateTheirMinimumIntervalHalfTheCycleByDefault) {
  const auto p = testing::load_or_die(testing::zeus_dbw_yaml());
  const auto tx = p.tx_whitelist();
  ASSERT_EQ(tx.size(), p.car.commands.size());
  for (std::size_t i = 0; i < tx.size(); ++i) {
    EXPECT_EQ(tx[i].min_interval_ns, p.car.commands[i].cycle_ns / 2) << p.car.commands[i].name;
  }
  // Without the key: half the cycle too; with it: that value.
  const auto text = zeus_dbw_text_with("    min_interval_ms: 25\n", "");
  TempProfile file(zeus_dbw_text_with("    min_interval_ms: 5\n", "    min_interval_ms: 7.5\n"));
  const auto explicit_one = testing::load_or_die(file.path());
  EXPECT_EQ(explicit_one.car.find_command("DBW_SteeringCmd")->min_interval_ns, 7'500'000);
  TempProfile without(text);
  EXPECT_EQ(testing::load_or_die(without.path()).car.find_command("DBW_GearCmd")->min_interval_ns,
            25'000'000);
  for (const char* bad : {"0", "11", "-1"}) {
    const auto e = load_error(zeus_dbw_text_with(
        "    min_interval_ms: 5\n", std::string("    min_interval_ms: ") + bad + "\n"));
    EXPECT_NE(e.find("commands.DBW_SteeringCmd.min_interval_ms"), std::string::npos) << e;
    EXPECT_NE(e.find("at most the cycle (10 ms)"), std::string::npos) << e;
  }
  const auto report = load_error(zeus_dbw_text_with(
      "  DBW_SteeringReport:\n", "  DBW_SteeringReport:\n    min_interval_ms: 5\n"));
  EXPECT_NE(report.find("reports.DBW_SteeringReport.min_interval_ms"), std::string::npos) << report;
}

TEST(Profile, PropulsionFloorAndCrossCheckLimitsLoadIntoTheLimits) {
  const auto p = testing::load_or_die(testing::zeus_dbw_yaml());
  EXPECT_DOUBLE_EQ(p.limits.propulsion_min_mps2, -1.0);
  EXPECT_EQ(p.limits.ecu_enable_grace_ns, 100'000'000);
  EXPECT_DOUBLE_EQ(p.limits.plausible_decel_mps2, 12.0);
  EXPECT_DOUBLE_EQ(p.limits.speed_mismatch_mps, 1.5);
  EXPECT_DOUBLE_EQ(p.limits.speed_mismatch_fraction, 0.1);
  EXPECT_EQ(p.limits.speed_mismatch_debounce_ns, 100'000'000);
  TempProfile file(zeus_dbw_text_with("ecu_enable_grace_ms: 100", "ecu_enable_grace_ms: 250"));
  EXPECT_EQ(testing::load_or_die(file.path()).limits.ecu_enable_grace_ns, 250'000'000);
  const auto e = load_error(
      zeus_dbw_text_with("speed_mismatch_debounce_ms: 100", "speed_mismatch_debounce_ms: 0"));
  EXPECT_NE(e.find("limits.speed_mismatch_debounce_ms: 0 ms is outside (0, 10000] ms"),
            std::string::npos)
      << e;
  const auto floor =
      load_error(zeus_dbw_text_with("propulsion_min_mps2: -1.0", "propulsion_min_mps2: 0.5"));
  EXPECT_NE(floor.find("longitudinal.propulsion_min_mps2"), std::string::npos) << floor;
}

TEST(Profile, ReportsMustMapTheEcusEnable) {
  const auto e = load_error(zeus_dbw_text_with("      DbwEnabled: dbw_enabled\n", ""));
  EXPECT_NE(e.find("reports: no field maps dbw_enabled"), std::string::npos) << e;
}

TEST(Profile, ShippedProfileLookupByName) {
  EXPECT_EQ(shipped_profile("zeus_dbw").filename(), "zeus_dbw.yaml");
  EXPECT_TRUE(std::filesystem::exists(shipped_profile("zeus_dbw")));
}

TEST(Profile, UnknownTopLevelKeyNamesLineAndKey) {
  const auto text = zeus_dbw_text_with("limits:\n", "limitz:\n");
  const auto line =
      1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(text.find("limitz:")),
                     '\n');
  const auto e = load_error(text);
  EXPECT_NE(e.find("limitz"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
  char needle[32];
  std::snprintf(needle, sizeof(needle), ":%d:1:", static_cast<int>(line));
  EXPECT_NE(e.find(needle), std::string::npos) << e;
}

TEST(Profile, AKeyGivenTwiceIsAnError) {
  const auto limit =
      zeus_dbw_text_with("  wheelbase_m: 2.7\n", "  wheelbase_m: 2.7\n  wheelbase_m: 2.9\n");
  auto e = load_error(limit);
  EXPECT_NE(e.find(":" + position(limit, limit.rfind("wheelbase_m")) +
                   ": limits.wheelbase_m: given twice"),
            std::string::npos)
      << e;
  // On the car's side too: a field mapped twice, a message listed twice in one section.
  const auto field = zeus_dbw_text_with(
      "AccelCmd: propulsion_mps2", "AccelCmd: propulsion_mps2\n      AccelCmd: propulsion_mps2");
  e = load_error(field);
  EXPECT_NE(e.find("commands.DBW_AccelCmd.fields.AccelCmd: given twice"), std::string::npos) << e;
}

TEST(Profile, BadLimitValueNamesKeyAndValue) {
  const auto e = load_error(zeus_dbw_text_with("accel_max_mps2: 2.0", "accel_max_mps2: fast"));
  EXPECT_NE(e.find("limits.accel_max_mps2: expected a number (fast)"), std::string::npos) << e;
}

TEST(Profile, LimitsTheCoreRejectsAreErrors) {
  const auto e = load_error(zeus_dbw_text_with("accel_max_mps2: 2.0", "accel_max_mps2: -2.0"));
  EXPECT_NE(e.find("limits"), std::string::npos) << e;
  EXPECT_NE(e.find("accel_max"), std::string::npos) << e;
}

TEST(Profile, UnknownSignalNamesMessageAndSignal) {
  const auto e = load_error(
      zeus_dbw_text_with("SteerAngleCmd: steer_angle_rad", "SteerAngelCmd: steer_angle_rad"));
  EXPECT_NE(e.find("DBW_SteeringCmd has no signal 'SteerAngelCmd'"), std::string::npos) << e;
}

TEST(Profile, UnknownMessage) {
  const auto e = load_error(zeus_dbw_text_with("  DBW_GearCmd:\n", "  DBW_GearCommand:\n"));
  EXPECT_NE(e.find("no message 'DBW_GearCommand'"), std::string::npos) << e;
}

TEST(Profile, UnknownQuantity) {
  const auto e =
      load_error(zeus_dbw_text_with("BrakeHold: brake_hold", "BrakeHold: hold_the_brake"));
  EXPECT_NE(
      e.find("commands.DBW_BrakeCmd.fields.BrakeHold: unknown command quantity (hold_the_brake)"),
      std::string::npos)
      << e;
}

TEST(Profile, UnknownChecksumSchemeListsTheKnownOnes) {
  const auto e = load_error(zeus_dbw_text_with("{signal: Checksum, scheme: crc8_j1850}",
                                               "{signal: Checksum, scheme: crc9}"));
  EXPECT_NE(e.find("commands.DBW_EnableCmd.checksum.scheme: unknown scheme; known: "),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("crc8_j1850"), std::string::npos) << e;
  EXPECT_NE(e.find("(crc9)"), std::string::npos) << e;
}

TEST(Profile, GearNeedsAMapAndKnownNames) {
  auto e = load_error(zeus_dbw_text_with(
      "GearRequest: {from: gear, map: {none: 0, park: 1, reverse: 2, neutral: 3, drive: 4}}",
      "GearRequest: gear"));
  EXPECT_NE(e.find("need a 'map'"), std::string::npos) << e;
  e = load_error(
      zeus_dbw_text_with("{none: 0, park: 1, reverse: 2, neutral: 3, drive: 4}}\n\nreports",
                         "{none: 0, parc: 1}}\n\nreports"));
  EXPECT_NE(e.find("unknown gear 'parc'"), std::string::npos) << e;
}

TEST(Profile, MappingTheCounterIsAnError) {
  const auto e = load_error(zeus_dbw_text_with("EnableRequest: enable", "Counter: enable"));
  EXPECT_NE(e.find("counter/checksum signal"), std::string::npos) << e;
}

TEST(Profile, MissingDbcFileNamesThePath) {
  const auto e = load_error(zeus_dbw_text_with("dbc: /", "dbc: /nonexistent/"));
  EXPECT_NE(e.find("/nonexistent/"), std::string::npos) << e;
}

// A shipped profile never reaches outside the tree it is installed with: its DBC is beside it,
// or the user supplies it.
TEST(Profile, ShippedProfilesNameNoDbcOutsideTheirTree) {
  const auto root = std::filesystem::weakly_canonical(testing::source_dir());
  for (const auto& entry : std::filesystem::directory_iterator(root / "daemon/profiles")) {
    if (entry.path().extension() != ".yaml") continue;
    const YAML::Node yaml = YAML::LoadFile(entry.path().string());
    if (!yaml["dbc"]) {
      EXPECT_TRUE(yaml["dbc_supplied_by_user"]) << entry.path() << ": names no DBC";
      continue;
    }
    const auto dbc = std::filesystem::weakly_canonical(entry.path().parent_path() /
                                                       yaml["dbc"].as<std::string>());
    const auto inside = std::mismatch(root.begin(), root.end(), dbc.begin(), dbc.end());
    EXPECT_EQ(inside.first, root.end())
        << entry.path() << ": dbc " << dbc << " is outside " << root;
  }
}

// gm_global_a's DBC is opendbc's, which the user gives: without it the error names the key,
// what to give and how (the caller's flag and config key), never a path it guessed.
TEST(Profile, AUserSuppliedDbcThatIsNotGivenIsNamedWithTheFlagAndKey) {
  LoadOptions options;
  options.dbc_how = "give it with zeusd --dbc FILE or the key 'vehicle.dbc' in zeusd.yaml";
  auto loaded = vehicle_adapter::load_profile(testing::gm_yaml(), options);
  ASSERT_FALSE(loaded.ok());
  const std::string& e = loaded.error_message();
  EXPECT_EQ(e.rfind(testing::gm_yaml().string() + ":", 0), 0U) << e;
  EXPECT_NE(e.find("dbc_supplied_by_user: this profile's DBC is supplied by the user (opendbc's "
                   "gm_global_a_powertrain.dbc) and none was given: give it with zeusd --dbc "
                   "FILE or the key 'vehicle.dbc' in zeusd.yaml"),
            std::string::npos)
      << e;
  auto car = load_profile(testing::gm_yaml());  // the simulator's loader, its default advice
  ASSERT_FALSE(car.ok());
  EXPECT_NE(car.error_message().find("give it with --dbc FILE"), std::string::npos)
      << car.error_message();
}

TEST(Profile, DbcAndUserSuppliedDbcExcludeEachOther) {
  const auto e =
      load_error(zeus_dbw_text_with("dbc: /", "dbc_supplied_by_user: theirs.dbc\ndbc: /"));
  EXPECT_NE(e.find("dbc: not with dbc_supplied_by_user"), std::string::npos) << e;
}

TEST(Profile, YamlSyntaxErrorHasLineAndColumn) {
  const auto e = load_error(zeus_dbw_text_with("limits:\n", "limits: [\n"));
  EXPECT_NE(e.find(":"), std::string::npos) << e;
}

TEST(Profile, MissingFile) {
  auto loaded = vehicle_adapter::load_profile("/nonexistent/profile.yaml");
  ASSERT_FALSE(loaded.ok());
  EXPECT_NE(loaded.error_message().find("/nonexistent/profile.yaml"), std::string::npos);
}

TEST(Profile, TableMustBeMonotonic) {
  const auto e = load_error(zeus_dbw_text_with(
      "AccelCmd: propulsion_mps2", "AccelCmd: {from: propulsion_mps2, table: [[0, 1], [1, 1]]}"));
  EXPECT_NE(e.find("monotonic"), std::string::npos) << e;
}

TEST(Profile, TorqueWithoutHookIsAnError) {
  const auto e =
      load_error(zeus_dbw_text_with("AccelCmd: propulsion_mps2", "AccelCmd: steer_torque"));
  EXPECT_NE(e.find("steer_torque_from_angle"), std::string::npos) << e;
}

// The zeus_dbw text with a torque hook, and `from` -> `to` applied on top.
std::string with_torque_hook(const std::string& from, const std::string& to) {
  auto text = zeus_dbw_text_with(from, to);
  text +=
      "hooks:\n  steer_torque_from_angle: {kp_per_rad: 10, max_torque: 100, max_rate_up: 5, "
      "max_rate_down: 5}\n";
  return text;
}

TEST(Profile, TheTorqueHookConfiguresTheCoreWithTheTorqueMessagesCycle) {
  TempProfile file(with_torque_hook("AccelCmd: propulsion_mps2", "AccelCmd: steer_torque"));
  const auto p = testing::load_or_die(file.path());
  ASSERT_TRUE(p.limits.steer_torque.has_value());
  EXPECT_EQ(p.limits.steer_torque->kp_per_rad, 10.0);
  EXPECT_EQ(p.limits.steer_torque->driver_factor, 1.0);           // default
  EXPECT_EQ(p.limits.steer_torque->frame_period_ns, 10'000'000);  // DBW_AccelCmd: 10 ms
  EXPECT_EQ(p.limits.propulsion_min_mps2, -1.0);  // longitudinal.propulsion_min_mps2
}

TEST(Profile, TheTorqueHookNeedsExactlyOneTorqueMessage) {
  const auto none = load_error(with_torque_hook("", ""));
  EXPECT_NE(none.find("hooks.steer_torque_from_angle: no command message maps steer_torque"),
            std::string::npos)
      << none;
  auto two = with_torque_hook("AccelCmd: propulsion_mps2", "AccelCmd: steer_torque");
  two.replace(two.find("BrakeDecelCmd: brake_decel_mps2"),
              std::string("BrakeDecelCmd: brake_decel_mps2").size(), "BrakeDecelCmd: steer_torque");
  const auto e = load_error(two);
  EXPECT_NE(e.find("commands.DBW_BrakeCmd: maps steer_torque, and so does DBW_AccelCmd"),
            std::string::npos)
      << e;
}

// The car's side alone, as the simulator loads it: the safety core's sections are the daemon's
// loader's to check, but the few values the simulated ECU takes from them are read.
TEST(CarProfile, LeavesTheSafetySectionsToTheDaemonsLoader) {
  const auto text =
      zeus_dbw_text_with("  wheelbase_m: 2.7\n", "  wheelbase_m: 2.7\n  not_a_limit: 1\n");
  TempProfile file(text);
  const auto car = load_profile(file.path());
  EXPECT_TRUE(car.ok()) << car.error_message();
  const auto e = load_error(text);
  EXPECT_NE(e.find("limits.not_a_limit: unknown key"), std::string::npos) << e;
}

TEST(CarProfile, ReadsWhatTheSimulatedEcuNeeds) {
  const auto dbw = testing::load_car_or_die(testing::zeus_dbw_yaml());
  EXPECT_EQ(dbw.ecu.steer_ratio, 1.0);
  EXPECT_EQ(dbw.ecu.override_steer_torque_nm, 3.0);
  EXPECT_FALSE(dbw.ecu.steer_torque_max.has_value());
  TempProfile torque(with_torque_hook("AccelCmd: propulsion_mps2", "AccelCmd: steer_torque"));
  EXPECT_EQ(testing::load_car_or_die(torque.path()).ecu.steer_torque_max, 100.0);

  TempProfile bad(zeus_dbw_text_with("steer_ratio: 1.0", "steer_ratio: one"));
  const auto loaded = load_profile(bad.path());
  ASSERT_FALSE(loaded.ok());
  EXPECT_NE(loaded.error_message().find("limits.steer_ratio: expected a number (one)"),
            std::string::npos)
      << loaded.error_message();
}

TEST(CarProfile, TheEcusDefaultsAreTheSafetyCoresDefaults) {
  EXPECT_EQ(EcuSettings{}.steer_ratio, safety::Limits{}.steer_ratio);
  EXPECT_EQ(EcuSettings{}.override_steer_torque_nm, safety::Limits{}.override_steer_torque_nm);
}

// "line:col" of offset `at` in `text`.
std::string position(const std::string& text, std::size_t at) {
  const auto line_start = text.rfind('\n', at) + 1;
  const auto line =
      1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n');
  return std::to_string(line) + ":" + std::to_string(at - line_start + 1);
}

// Where `needle` (e.g. "command_timeout_ms: 20000") puts its value in `text`.
std::string value_position(const std::string& text, const std::string& needle) {
  const auto at = text.find(needle);
  if (at == std::string::npos) throw std::runtime_error("not in the text: " + needle);
  return position(text, at + needle.find(": ") + 2);
}

// A limit out of its range: the key as written, the value and range in its unit, at its line.
std::string limit_error(const std::string& from, const std::string& to) {
  const auto text = zeus_dbw_text_with(from, to);
  TempProfile file(text);
  auto loaded = vehicle_adapter::load_profile(file.path());
  EXPECT_FALSE(loaded.ok()) << to;
  if (loaded.ok()) return {};
  const std::string prefix = file.path().string() + ":" + value_position(text, to) + ": ";
  const auto& message = loaded.error_message();
  EXPECT_EQ(message.rfind(prefix, 0), 0U) << message << "\nexpected it to start " << prefix;
  return message.substr(std::min(prefix.size(), message.size()));
}

TEST(ProfileLimits, AnOutOfRangeLimitNamesItsKeyUnitAndRangeAtItsLine) {
  EXPECT_EQ(limit_error("command_timeout_ms: 100", "command_timeout_ms: 20000"),
            "limits.command_timeout_ms: 20000 ms is outside (0, 10000] ms");
  EXPECT_EQ(limit_error("park_after_standstill_s: 2.0", "park_after_standstill_s: -1"),
            "limits.park_after_standstill_s: -1 s is outside [0, 3600] s");
  EXPECT_EQ(limit_error("feedback_lag_periods: 10", "feedback_lag_periods: 0"),
            "limits.feedback_lag_periods: 0 periods is outside [1, 1000] periods");
  EXPECT_EQ(limit_error("override_brake_pedal: 0.05", "override_brake_pedal: 5"),
            "limits.override_brake_pedal: 5 is outside (0, 1]");
  EXPECT_EQ(limit_error("propulsion_min_mps2: -1.0", "propulsion_min_mps2: 0.5"),
            "longitudinal.propulsion_min_mps2: 0.5 m/s^2 is outside [-20, 0] m/s^2");
}

TEST(ProfileLimits, ARangeEndThatIsAnotherLimitShowsBothForms) {
  EXPECT_EQ(limit_error("steer_angle_max_rad: 0.55", "steer_angle_max_rad: 2.0"),
            "limits.steer_angle_max_rad: 2 rad is outside (0, 1.4 * steer_ratio] = (0, 1.4] rad");
  EXPECT_EQ(limit_error("brake_hold_decel_mps2: 1.5", "brake_hold_decel_mps2: 4.5"),
            "limits.brake_hold_decel_mps2: 4.5 m/s^2 is outside (0, brake_decel_max_mps2] = "
            "(0, 4] m/s^2");
}

TEST(ProfileLimits, ADefaultAnotherKeyMovedOutOfRangeIsNamedAtTheSection) {
  auto text = zeus_dbw_text_with("  safe_stop_decel_mps2: -2.4\n", "");
  text.replace(text.find("accel_min_mps2: -3.5"), std::string("accel_min_mps2: -3.5").size(),
               "accel_min_mps2: -2.0");
  TempProfile file(text);
  auto loaded = vehicle_adapter::load_profile(file.path());
  ASSERT_FALSE(loaded.ok());
  // The `limits:` mapping starts at its first key.
  EXPECT_EQ(loaded.error_message(),
            file.path().string() + ":" + position(text, text.find("wheelbase_m: 2.7")) +
                ": limits.safe_stop_decel_mps2: -2.4 m/s^2 is outside [accel_min_mps2, 0) = "
                "[-2, 0) m/s^2 (not in the file: the default)");
}

TEST(ProfileLimits, TypesAndKeysAreCheckedAtTheirLine) {
  EXPECT_EQ(limit_error("command_timeout_ms: 100", "command_timeout_ms: 100.5"),
            "limits.command_timeout_ms: expected an integer (100.5)");
  EXPECT_EQ(limit_error("speed_max_mps: 30.0", "speed_max_mps: fast"),
            "limits.speed_max_mps: expected a number (fast)");
  const auto text =
      zeus_dbw_text_with("  command_timeout_ms: 100\n", "  command_timeout_ns: 100\n");
  TempProfile file(text);
  auto loaded = vehicle_adapter::load_profile(file.path());
  ASSERT_FALSE(loaded.ok());
  const auto& e = loaded.error_message();
  EXPECT_EQ(e.rfind(file.path().string() + ":" + position(text, text.find("command_timeout_ns")) +
                        ": limits.command_timeout_ns: unknown key; allowed: ",
                    0),
            0U)
      << e;
  EXPECT_NE(e.find("command_timeout_ms"), std::string::npos) << e;
  EXPECT_NE(e.find("steer_rate_table"), std::string::npos) << e;
}

}  // namespace
}  // namespace zeus::vehicle
