// Counter/checksum hooks: the byte-level algorithms, zeus_dbw.dbc (CRC-8 J1850), and the GM
// Global-A schemes checked against opendbc's formulas written in terms of signal values.
#include "zeus/dbc/integrity.hpp"

#include <gtest/gtest.h>

#include "corpus_path.hpp"
#include "zeus/dbc/codec.hpp"
#include "zeus/dbc/parser.hpp"

namespace zeus::dbc {
namespace {

TEST(DbcChecksum, Crc8J1850AndXorKnownValues) {
  const std::string check = "123456789";
  const std::span<const std::uint8_t> bytes(reinterpret_cast<const std::uint8_t*>(check.data()),
                                            check.size());
  EXPECT_EQ(crc8_j1850(bytes), 0x4B);  // the catalogued CRC-8/SAE-J1850 check value
  EXPECT_EQ(crc8_j1850({}), 0x00);
  const std::array<std::uint8_t, 4> x = {0x01, 0x02, 0x04, 0x80};
  EXPECT_EQ(xor8(x), 0x87);
  EXPECT_NE(ChecksumRegistry::instance().find("crc8_j1850"), nullptr);
  EXPECT_EQ(ChecksumRegistry::instance().find("nope"), nullptr);
  EXPECT_FALSE(ChecksumRegistry::instance().add(
      "xor8", [](const ChecksumInput&) { return std::uint64_t{0}; }));
}

Database load_dbw() {
  ParseResult r = parse_file(std::string(ZEUS_SOURCE_DIR) + "/dbc/zeus_dbw.dbc");
  EXPECT_TRUE(r.ok()) << r.error_message();
  return r.ok() ? std::move(*r.database) : Database{};
}

TEST(DbcIntegrity, ZeusDbwCrc8AndRollingCounter) {
  Database db = load_dbw();
  ASSERT_TRUE(
      db.configure_integrity("DBW_EnableCmd", {"crc8_j1850", "Checksum", "Counter", std::nullopt})
          .ok());
  const Message& m = *db.find_message("DBW_EnableCmd");
  EXPECT_TRUE(has_checksum(m));
  EXPECT_TRUE(has_counter(m));
  const std::array<SignalAssignment, 1> values = {SignalAssignment{"EnableRequest", 1.0}};
  EncodeOptions options;
  options.counter = 21;  // wraps to 5 in a 4-bit counter
  auto frame = encode_frame(m, values, options);
  ASSERT_TRUE(frame.ok()) << frame.error_message();
  EXPECT_EQ(counter_value(m, *frame), 5U);
  // The DBC's comment: CRC-8 J1850 over bytes 0..6, in byte 7.
  EXPECT_EQ(frame->data[7], crc8_j1850(std::span<const std::uint8_t>(frame->data.data(), 7)));
  EXPECT_TRUE(verify_checksum(m, *frame));
  CanFrame corrupted = *frame;
  corrupted.data[0] ^= 0x01;
  EXPECT_FALSE(verify_checksum(m, corrupted));
  ASSERT_TRUE(apply_integrity(m, corrupted, 6).ok());
  EXPECT_TRUE(verify_checksum(m, corrupted));
  EXPECT_EQ(counter_value(m, corrupted), 6U);
  EXPECT_EQ(next_counter(m, 15), 0U);
  EXPECT_TRUE(counter_follows(m, 15, 0));
  EXPECT_FALSE(counter_follows(m, 3, 5));
  CanFrame short_frame = *frame;
  short_frame.len = 6;
  EXPECT_FALSE(verify_checksum(m, short_frame));
  EXPECT_FALSE(apply_checksum(m, short_frame).ok());
}

TEST(DbcIntegrity, ConfigurationErrorsNameTheProblem) {
  Database db = load_dbw();
  EXPECT_EQ(db.configure_integrity("Nope", {"xor8", "Checksum", "", std::nullopt}).error_message(),
            "configure_integrity: no message named 'Nope'");
  EXPECT_EQ(db.configure_integrity("DBW_EnableCmd", {"crc99", "Checksum", "", std::nullopt})
                .error_message(),
            "configure_integrity: message 'DBW_EnableCmd': unknown checksum scheme 'crc99'");
  EXPECT_EQ(
      db.configure_integrity("DBW_EnableCmd", {"xor8", "Sum", "", std::nullopt}).error_message(),
      "configure_integrity: message 'DBW_EnableCmd': no checksum signal 'Sum'");
  EXPECT_NE(db.configure_integrity("DBW_EnableCmd", {"xor8", "Counter", "", std::nullopt})
                .error_message()
                .find("has 4 bits, scheme 'xor8' needs 8"),
            std::string::npos);
  EXPECT_FALSE(db.configure_integrity("DBW_EnableCmd", {"", "", "Counter", 17}).ok());
  CanFrame empty;
  EXPECT_FALSE(apply_checksum(*db.find_message("DBW_EnableCmd"), empty).ok());
}

TEST(DbcIntegrity, ConfiguredFromDbcAttributes) {
  const char* text =
      "BO_ 16 Cmd: 3 E\n"
      " SG_ Value : 0|8@1+ (1,0) [0|0] \"\" E\n"
      " SG_ Count : 8|4@1+ (1,0) [0|0] \"\" E\n"
      " SG_ Sum : 16|8@1+ (1,0) [0|0] \"\" E\n"
      "BA_DEF_ BO_ \"ZeusChecksum\" STRING ;\n"
      "BA_DEF_ BO_ \"ZeusChecksumSignal\" STRING ;\n"
      "BA_DEF_ BO_ \"ZeusCounterSignal\" STRING ;\n"
      "BA_ \"ZeusChecksum\" BO_ 16 \"xor8\";\n"
      "BA_ \"ZeusChecksumSignal\" BO_ 16 \"Sum\";\n"
      "BA_ \"ZeusCounterSignal\" BO_ 16 \"Count\";\n";
  ParseResult r = parse_string(text);
  ASSERT_TRUE(r.ok()) << r.error_message();
  const Message& m = r.value().messages[0];
  ASSERT_TRUE(has_checksum(m));
  const std::array<SignalAssignment, 1> values = {SignalAssignment{"Value", 90.0}};
  EncodeOptions options;
  options.counter = 3;
  auto frame = encode_frame(m, values, options);
  ASSERT_TRUE(frame.ok()) << frame.error_message();
  EXPECT_EQ(frame->data[1], 0x03);
  EXPECT_EQ(frame->data[2], 0x5A ^ 0x03);
}

class GmGlobalA : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto dir = test::corpus_dir("opendbc_gm");
    ZEUS_REQUIRE_CORPUS(dir);
    ParseResult r = parse_file(dir / "gm_global_a_powertrain.dbc");
    ASSERT_TRUE(r.ok()) << r.error_message();
    db = std::move(*r.database);
    ASSERT_TRUE(db.configure_integrity("ASCMLKASteeringCmd",
                                       {"gm_lkas_steer_12bit", "LKASteeringCmdChecksum",
                                        "RollingCounter", std::nullopt})
                    .ok());
    ASSERT_TRUE(db.configure_integrity("ASCMGasRegenCmd", {"gm_gas_regen", "GasRegenChecksum",
                                                           "RollingCounter", std::nullopt})
                    .ok());
    ASSERT_TRUE(db.configure_integrity("EBCMFrictionBrakeCmd",
                                       {"gm_friction_brake", "FrictionBrakeChecksum",
                                        "RollingCounter", std::nullopt})
                    .ok());
  }
  std::uint64_t decoded_raw(const Message& m, const CanFrame& f, const char* signal) {
    return extract_raw(m, *m.signal_index(signal), f.payload());
  }
  Database db;
};

TEST_F(GmGlobalA, LkasSteeringChecksumMatchesOpendbcFormula) {
  const Message& m = *db.find_message("ASCMLKASteeringCmd");
  EncodeOptions options;
  options.check_range = false;  // the DBC declares [0|0]
  for (int active = 0; active <= 1; ++active) {
    for (int steer : {0, 1, 100, 1023, -1, -300, -1024}) {
      for (std::uint64_t idx = 0; idx < 4; ++idx) {
        const std::array<SignalAssignment, 2> values = {
            SignalAssignment{"LKASteeringCmdActive", static_cast<double>(active)},
            SignalAssignment{"LKASteeringCmd", static_cast<double>(steer)}};
        options.counter = idx;
        auto frame = encode_frame(m, values, options);
        ASSERT_TRUE(frame.ok()) << frame.error_message();
        // opendbc gmcan.create_steering_control:
        //   0x1000 - (lkas_active << 11) - (apply_steer & 0x7ff) - idx, packed into 12 bits.
        const std::uint64_t expected = (0x1000U - (static_cast<std::uint64_t>(active) << 11) -
                                        (static_cast<std::uint64_t>(steer) & 0x7FFU) - idx) &
                                       0xFFFU;
        EXPECT_EQ(decoded_raw(m, *frame, "LKASteeringCmdChecksum"), expected)
            << "active " << active << " steer " << steer << " idx " << idx;
        EXPECT_TRUE(verify_checksum(m, *frame));
        EXPECT_EQ(counter_value(m, *frame), idx);
      }
    }
  }
}

TEST_F(GmGlobalA, GasRegenChecksumMatchesOpendbcFormula) {
  const Message& m = *db.find_message("ASCMGasRegenCmd");
  EncodeOptions options;
  options.check_range = false;
  for (double torque : {-22534.0, 0.0, 1234.5, 43001.875}) {
    for (std::uint64_t idx = 0; idx < 4; ++idx) {
      const std::array<SignalAssignment, 3> values = {
          SignalAssignment{"GasRegenCmdActive", 1.0}, SignalAssignment{"GasRegenCmd", torque},
          SignalAssignment{"GasRegenFullStopActive", idx == 2 ? 1.0 : 0.0}};
      options.counter = idx;
      auto frame = encode_frame(m, values, options);
      ASSERT_TRUE(frame.ok()) << frame.error_message();
      const auto& d = frame->data;
      // opendbc gmcan.create_gas_regen_command over the packed bytes dat[1..3].
      const std::uint64_t expected = (((0xFFU - d[1]) & 0xFFU) << 16) |
                                     (((0xFFU - d[2]) & 0xFFU) << 8) |
                                     ((0x100U - d[3] - idx) & 0xFFU);
      EXPECT_EQ(decoded_raw(m, *frame, "GasRegenChecksum"), expected) << torque << " " << idx;
      EXPECT_TRUE(verify_checksum(m, *frame));
    }
  }
}

TEST_F(GmGlobalA, FrictionBrakeChecksumMatchesOpendbcFormula) {
  const Message& m = *db.find_message("EBCMFrictionBrakeCmd");
  EncodeOptions options;
  options.check_range = false;
  for (std::uint64_t mode : {0x1U, 0x9U, 0xAU, 0xDU}) {
    for (int apply_brake : {0, 1, 250, 400, 2047}) {
      for (std::uint64_t idx = 0; idx < 4; ++idx) {
        const std::array<SignalAssignment, 2> values = {
            SignalAssignment{"FrictionBrakeMode", static_cast<double>(mode)},
            SignalAssignment{"FrictionBrakeCmd", static_cast<double>(-apply_brake)}};
        options.counter = idx;
        auto frame = encode_frame(m, values, options);
        ASSERT_TRUE(frame.ok()) << frame.error_message();
        // opendbc gmcan.create_friction_brake_command.
        const std::uint64_t brake = (0x1000U - static_cast<std::uint64_t>(apply_brake)) & 0xFFFU;
        const std::uint64_t expected = (0x10000U - (mode << 12) - brake - idx) & 0xFFFFU;
        EXPECT_EQ(decoded_raw(m, *frame, "FrictionBrakeChecksum"), expected)
            << mode << " " << apply_brake << " " << idx;
        EXPECT_TRUE(verify_checksum(m, *frame));
        CanFrame bad = *frame;
        bad.data[4] ^= 0x01;  // a different counter no longer matches
        EXPECT_FALSE(verify_checksum(m, bad));
      }
    }
  }
}

}  // namespace
}  // namespace zeus::dbc
