// Two implementations, one answer: random command frames encoded by the product's DBC library
// (zeus_dbc: its bit packing, counters and checksums) must decode to the same raw values with
// the checker's own bit extraction, and carry the checksum the checker computes itself. A
// disagreement is a bug in one of them. (This test links zeus_dbc; the checker never does.)
#include <gtest/gtest.h>

#include <random>

#include "zeus/dbc/codec.hpp"
#include "zeus/dbc/parser.hpp"
#include "zeus/envelope/checker.hpp"

namespace zeus::envelope {
namespace {

void cross_check(const std::filesystem::path& profile_yaml, const std::filesystem::path& dbc_path,
                 bool strict) {
  const auto checker = make_checker(profile_yaml, dbc_path);
  dbc::ParseOptions options;
  options.strict = strict;
  auto parsed = dbc::parse_file(dbc_path, options);
  ASSERT_TRUE(parsed.ok()) << parsed.error_message();
  dbc::Database db = std::move(*parsed.database);
  std::mt19937_64 random(20261221);
  int frames = 0;
  for (const auto& spec : checker.profile().commands) {
    SCOPED_TRACE(spec.name);
    dbc::IntegritySpec integrity{spec.checksum_scheme, spec.checksum_signal, spec.counter, {}};
    ASSERT_TRUE(db.configure_integrity(spec.name, integrity).ok());
    const dbc::Message* product = db.find_message(spec.name);
    const MessageDef* ours = checker.dbc().find(spec.name);
    ASSERT_NE(product, nullptr);
    ASSERT_NE(ours, nullptr);
    for (int n = 0; n < 2000; ++n) {
      std::vector<dbc::SignalAssignment> values;
      std::vector<std::uint64_t> raws;
      for (const auto& signal : product->signals) {
        if (signal.name == spec.checksum_signal || signal.name == spec.counter) continue;
        const std::uint64_t mask =
            signal.length >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << signal.length) - 1;
        raws.push_back(random() & mask);
        values.push_back({signal.name, dbc::RawValue{raws.back()}});
      }
      dbc::EncodeOptions encode;
      encode.check_range = false;
      encode.counter = random() % 4;
      const auto frame = dbc::encode_frame(*product, values, encode);
      ASSERT_TRUE(frame.ok()) << frame.error_message();
      RecordedFrame f;
      f.id = frame.value().id;
      f.extended = frame.value().extended;
      f.length = frame.value().len;
      std::copy_n(frame.value().data.begin(), f.length, f.data.begin());
      f.direction = Direction::kTransmitted;
      f.line = 1;
      for (std::size_t i = 0; i < values.size(); ++i) {
        const SignalDef* s = ours->signal(values[i].signal);
        ASSERT_NE(s, nullptr);
        std::uint64_t raw = 0;
        ASSERT_TRUE(extract_bits({f.data.data(), f.length}, s->bits, raw));
        ASSERT_EQ(raw, raws[i]) << s->name << " in " << format_frame(f);
      }
      RecordedFrame sealed = f;
      checker.seal(sealed);
      ASSERT_EQ(format_frame(sealed), format_frame(f)) << "checksums disagree";
      ++frames;
    }
  }
  EXPECT_GE(frames, 6000);
}

TEST(ProductCrossCheck, ZeusDbwFramesAgree) {
  const std::filesystem::path src(ZEUS_SOURCE_DIR);
  cross_check(src / "daemon/profiles/zeus_dbw.yaml", src / "dbc/zeus_dbw.dbc", true);
}

TEST(ProductCrossCheck, GmGlobalAFramesAgree) {
  const auto dbc =
      std::filesystem::path(ZEUS_SHARED_DATA) / "dbc/opendbc_gm/gm_global_a_powertrain.dbc";
  if (!std::filesystem::exists(dbc)) GTEST_SKIP() << dbc << " not present";
  cross_check(std::filesystem::path(ZEUS_SOURCE_DIR) / "daemon/profiles/gm_global_a.yaml", dbc,
              false);
}

}  // namespace
}  // namespace zeus::envelope
