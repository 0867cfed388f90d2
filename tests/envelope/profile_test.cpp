#include "zeus/envelope/profile.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "zeus/envelope/error.hpp"

namespace zeus::envelope {
namespace {

const std::filesystem::path kProfiles = std::filesystem::path(ZEUS_SOURCE_DIR) / "daemon/profiles";

TEST(EnvelopeProfile, ReadsZeusDbw) {
  const auto p = load_envelope_profile(kProfiles / "zeus_dbw.yaml");
  EXPECT_EQ(p.name, "zeus_dbw");
  EXPECT_EQ(std::filesystem::weakly_canonical(p.dbc_path),
            std::filesystem::weakly_canonical(std::filesystem::path(ZEUS_SOURCE_DIR) /
                                              "dbc/zeus_dbw.dbc"));
  EXPECT_DOUBLE_EQ(p.limits.steer_angle_max_rad, 0.55);
  EXPECT_DOUBLE_EQ(p.limits.steer_ratio, 1.0);
  EXPECT_DOUBLE_EQ(p.limits.brake_rate_max_mps3, 10.0);  // not in the file: the default
  EXPECT_DOUBLE_EQ(p.propulsion_min_mps2, -1.0);
  EXPECT_DOUBLE_EQ(p.limits.steer_rate_at(0.0), 0.6);
  EXPECT_DOUBLE_EQ(p.limits.steer_rate_at(10.0), 0.275);
  EXPECT_DOUBLE_EQ(p.limits.steer_rate_at(-10.0), 0.275);
  EXPECT_DOUBLE_EQ(p.limits.steer_rate_at(99.0), 0.06);
  EXPECT_DOUBLE_EQ(p.limits.fastest_steer_rate(), 0.6);
  ASSERT_EQ(p.commands.size(), 5U);
  const MessageSpec& steering = p.commands[1];
  EXPECT_EQ(steering.name, "DBW_SteeringCmd");
  EXPECT_EQ(steering.counter, "Counter");
  EXPECT_EQ(steering.checksum_signal, "Checksum");
  EXPECT_EQ(steering.checksum_scheme, "crc8_j1850");
  ASSERT_NE(steering.field("steer_angle_rad"), nullptr);
  EXPECT_EQ(steering.field("steer_angle_rad")->signal, "SteerAngleCmd");
  const MessageSpec& accel = p.commands[2];
  ASSERT_EQ(accel.fields.size(), 4U);
  EXPECT_EQ(accel.fields[1].constant, 0.0);  // TorqueCmd: {value: 0}
  const FieldSpec* gear = p.commands[4].field("gear");
  ASSERT_NE(gear, nullptr);
  EXPECT_DOUBLE_EQ(gear->to_quantity(4), 4.0);  // drive
  EXPECT_DOUBLE_EQ(gear->to_quantity(1), 1.0);  // park
  EXPECT_TRUE(std::isnan(gear->to_quantity(7)));
  ASSERT_EQ(p.reports.size(), 6U);
  EXPECT_EQ(p.reports[2].field("speed_mps")->signal, "VehicleSpeed");
}

TEST(EnvelopeProfile, ReadsGmTablesAndMaps) {
  const auto p = load_envelope_profile(kProfiles / "gm_global_a.yaml");
  EXPECT_DOUBLE_EQ(p.limits.steer_ratio, 16.8);
  const FieldSpec* gas = p.commands[1].field("propulsion_mps2");
  ASSERT_NE(gas, nullptr);
  EXPECT_TRUE(gas->raw);
  EXPECT_DOUBLE_EQ(gas->to_quantity(2048), 0.0);
  EXPECT_DOUBLE_EQ(gas->to_quantity(3072), 2.0);
  EXPECT_DOUBLE_EQ(gas->to_quantity(1404), -1.0);
  EXPECT_DOUBLE_EQ(gas->to_quantity(4000), 2.0);  // ends held
  const FieldSpec* brake = p.commands[2].field("brake_decel_mps2");
  EXPECT_DOUBLE_EQ(brake->to_quantity(-200), 1.5);  // falling table, inverted
  const FieldSpec* prndl = p.reports.back().field("gear");
  EXPECT_DOUBLE_EQ(prndl->to_quantity(6), 4.0);  // drive: [4, 5, 6, 7]
  EXPECT_DOUBLE_EQ(p.reports[2].field("speed_mps")->to_quantity(10.0), 4.4704);
  EXPECT_EQ(p.commands[0].cycle_ms, 20.0);
}

TEST(EnvelopeProfile, ErrorsNameFileLineAndKey) {
  const auto dir = std::filesystem::temp_directory_path() / "zeus_envelope_profile_test";
  std::filesystem::create_directories(dir);
  const auto error = [&](const std::string& yaml) {
    const auto path = dir / "p.yaml";
    std::ofstream(path) << yaml;
    try {
      load_envelope_profile(path);
    } catch (const InputError& e) {
      return std::string(e.what()).substr(path.string().size());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("limits:\n  accel_max_mps2: fast\ncommands: {A: {}}\n"),
            ":2: limits.accel_max_mps2: expected a number, found 'fast'");
  EXPECT_EQ(error("limits:\n  steer_rate_table: [[0, 1], [2]]\ncommands: {A: {}}\n"),
            ":2: limits.steer_rate_table: expected a [x, y] pair");
  EXPECT_EQ(error("commands:\n  A:\n    checksum: crc\n"),
            ":3: commands.A.checksum: expected {signal: NAME, scheme: NAME}");
  EXPECT_EQ(error("commands:\n  A:\n    fields:\n      S: {scale: 2}\n"),
            ":4: commands.A.fields.S: names no quantity and no value");
  EXPECT_EQ(error("name: x\n"), ": no commands: nothing to check");
  EXPECT_EQ(error("commands: [\n"), ":2: end of sequence flow not found");
  EXPECT_THROW(load_envelope_profile(dir / "missing.yaml"), InputError);
}

}  // namespace
}  // namespace zeus::envelope
