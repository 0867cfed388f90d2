// gm_global_a: openpilot's three GM checksums on frames worked out by hand from their published
// formulas (opendbc/car/gm/gmcan.py) and opendbc's DBC layout, and panda's torque rules.
#include <gtest/gtest.h>

#include <array>
#include <filesystem>

#include "synth.hpp"
#include "zeus/envelope/checker.hpp"

namespace zeus::envelope {
namespace {

using test::listing;
using test::rules_at;

const std::filesystem::path kDbc =
    std::filesystem::path(ZEUS_SHARED_DATA) / "dbc/opendbc_gm/gm_global_a_powertrain.dbc";

class Gm : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(kDbc)) GTEST_SKIP() << kDbc << " not present";
    checker_.emplace(make_checker(
        std::filesystem::path(ZEUS_SOURCE_DIR) / "daemon/profiles/gm_global_a.yaml", kDbc));
  }

  RecordedFrame frame(const char* line) {
    auto r = parse_recording(line, "gm.log");
    return r.frames.at(0);
  }

  CheckSummary check(std::vector<RecordedFrame> frames) {
    Recording r{"gm.log", std::move(frames)};
    test::renumber(r);
    return checker_->check(r);
  }

  std::optional<EnvelopeChecker> checker_;
};

// 180#292306DB: counter 2 (byte 0 bits 5-4), LKASteeringCmdActive 1 (bit 3), LKASteeringCmd
// 0x123 (byte 0 bits 2-0, byte 1); checksum 0x1000 - (1 << 11) - 0x123 - 2 = 0x6DB in byte 2
// bits 3-0 and byte 3.
constexpr const char* kLkas = "(1.000000) can0 180#292306DB T";
// 315#AF3850C701: mode 10 (braking) in byte 0 bits 7-4, FrictionBrakeCmd -200 = 0xF38 (12 bits)
// in byte 0 bits 3-0 and byte 1; checksum 0x10000 - (10 << 12) - 0xF38 - 1 = 0x50C7 in bytes
// 2-3; counter 1 in byte 4 bits 1-0.
constexpr const char* kBrake = "(1.000000) can0 315#AF3850C701 T";
// 2CB#C1400C0000BFF3FD: active 1 (byte 0 bit 0), counter 3 (bits 7-6), GasRegenAccType 1
// (byte 1 bits 7-6), GasRegenCmd 3072 = 0xC00 (byte 1 bits 2-0, bytes 2-3); checksum
// (0xFF - 0x40) << 16 | (0xFF - 0x0C) << 8 | (0x100 - 0x00 - 3) = 0xBFF3FD from byte 4 bit 0.
constexpr const char* kGas = "(1.000000) can0 2CB#C1400C0000BFF3FD T";

TEST_F(Gm, HandComputedChecksumsPass) {
  const auto s = check({frame(kLkas), frame(kBrake), frame(kGas)});
  for (int line = 1; line <= 3; ++line) {
    EXPECT_FALSE(rules_at(s, line).contains("checksum")) << listing(s);
  }
  EXPECT_DOUBLE_EQ(*checker_->physical(frame(kLkas), "LKASteeringCmd"), 0x123);
  EXPECT_DOUBLE_EQ(*checker_->physical(frame(kBrake), "FrictionBrakeCmd"), -200);
  EXPECT_DOUBLE_EQ(*checker_->physical(frame(kGas), "GasRegenCmd"), 3072 * 0.125 - 22534);
}

TEST_F(Gm, EveryFlippedSignalBitFailsTheChecksum) {
  // The GM formulas cover their message's signals (bits no signal uses are not covered).
  for (const char* line : {kLkas, kBrake, kGas}) {
    const RecordedFrame good = frame(line);
    const MessageDef* m = checker_->message_of(good);
    ASSERT_NE(m, nullptr);
    std::array<std::uint8_t, 64> used{};
    for (const auto& signal : m->signals) {
      // opendbc's gas formula covers bytes 1-3 and the counter, not the active bit in byte 0.
      if (signal.name == "GasRegenCmdActive") continue;
      ASSERT_TRUE(insert_bits({used.data(), good.length}, signal.bits, ~std::uint64_t{0}));
    }
    int flipped = 0;
    for (std::size_t bit = 0; bit < good.length * 8U; ++bit) {
      if ((used[bit / 8] >> (bit % 8) & 1U) == 0) continue;
      RecordedFrame bad = good;
      bad.data[bit / 8] ^= static_cast<std::uint8_t>(1U << (bit % 8));
      const auto s = check({bad});
      EXPECT_TRUE(rules_at(s, 1).contains("checksum")) << line << " bit " << bit;
      ++flipped;
    }
    EXPECT_GT(flipped, 20) << line;
  }
}

TEST_F(Gm, SealAgreesWithTheHandComputedFrames) {
  for (const char* line : {kLkas, kBrake, kGas}) {
    RecordedFrame f = frame(line);
    const RecordedFrame expected = f;
    const MessageDef* m = checker_->message_of(f);
    for (const auto& spec : checker_->profile().commands) {
      if (spec.name == m->name) {
        ASSERT_TRUE(
            insert_bits({f.data.data(), f.length}, m->signal(spec.checksum_signal)->bits, 0));
      }
    }
    ASSERT_NE(format_frame(f), format_frame(expected));
    checker_->seal(f);
    EXPECT_EQ(format_frame(f), format_frame(expected));
  }
}

std::vector<RecordedFrame> torque_frames(const EnvelopeChecker& c,
                                         const std::vector<int>& torques) {
  std::vector<RecordedFrame> frames;
  const MessageDef* m = c.dbc().find("ASCMLKASteeringCmd");
  for (std::size_t i = 0; i < torques.size(); ++i) {
    RecordedFrame f;
    f.stamp_ns = 1'000'000'000 + static_cast<std::int64_t>(i) * 20'000'000;
    f.interface = "can0";
    f.id = m->id;
    f.length = static_cast<std::uint8_t>(m->length);
    f.direction = Direction::kTransmitted;
    c.set_physical(f, "LKASteeringCmdActive", 1);
    c.set_physical(f, "LKASteeringCmd", torques[i]);
    c.set_physical(f, "RollingCounter", static_cast<double>(i % 4));
    c.seal(f);
    frames.push_back(f);
  }
  return frames;
}

TEST_F(Gm, TorqueLimitsPerFrame) {
  // max_torque 300, max_rate_up 10, max_rate_down 15 (the profile's hook).
  auto s = check(torque_frames(*checker_, {0, 10, 20, 30, 15, 0, -10, -20, -5}));
  EXPECT_TRUE(s.violations.empty()) << listing(s);
  s = check(torque_frames(*checker_, {0, 10, 25}));
  EXPECT_EQ(rules_at(s, 3), std::set<std::string>{"steer_torque_rate"}) << listing(s);
  s = check(torque_frames(*checker_, {0, 10, 20, 0}));  // down by 20 > 15
  EXPECT_EQ(rules_at(s, 4), std::set<std::string>{"steer_torque_rate"}) << listing(s);
  std::vector<int> ramp;
  for (int t = 0; t <= 310; t += 10) ramp.push_back(t);
  s = check(torque_frames(*checker_, ramp));
  EXPECT_EQ(test::all_rules(s), std::set<std::string>{"steer_torque"}) << listing(s);
  EXPECT_EQ(s.violations.size(), 1U) << listing(s);  // only 310
}

TEST_F(Gm, TorqueAgainstTheDriver) {
  // Driver torque -2 Nm (PSCMStatus): hi = max(min(300, 300 + (65 - 200) * 4), 0) = 0, so no
  // positive torque may grow; one that shrinks toward the bound is the core bringing it down.
  const MessageDef* status = checker_->dbc().find("PSCMStatus");
  auto frames = torque_frames(*checker_, {0, 10, 20, 10, 20});
  std::vector<RecordedFrame> all;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    RecordedFrame report;
    report.stamp_ns = frames[i].stamp_ns - 1'000'000;
    report.id = status->id;
    report.length = static_cast<std::uint8_t>(status->length);
    report.direction = Direction::kReceived;
    checker_->set_physical(report, "LKADriverAppldTrq", i < 2 ? 0.0 : -2.0);
    all.push_back(report);
    all.push_back(frames[i]);
  }
  const auto s = check(all);
  EXPECT_TRUE(rules_at(s, 6).empty()) << listing(s);  // 20 while the driver still read 0 nearby
  EXPECT_TRUE(rules_at(s, 8).empty()) << listing(s);  // 20 -> 10: coming down
  EXPECT_EQ(rules_at(s, 10), std::set<std::string>{"steer_torque_driver"}) << listing(s);
}

TEST_F(Gm, TorqueWhileReleased) {
  auto frames = torque_frames(*checker_, {0, 10});
  checker_->set_physical(frames[1], "LKASteeringCmdActive", 0);
  checker_->seal(frames[1]);
  const auto s = check(frames);
  EXPECT_EQ(rules_at(s, 2), std::set<std::string>{"steer_torque"}) << listing(s);
}

}  // namespace
}  // namespace zeus::envelope
