// Every shared corpus file loads (or, when deliberately invalid, fails strictly with a precise
// message and loads non-strictly) and round-trips through the writer; golden vectors taken
// from cantools' own test suite and from the files' definitions.
#include <gtest/gtest.h>

#include <map>

#include "corpus_path.hpp"
#include "zeus/dbc/codec.hpp"
#include "zeus/dbc/parser.hpp"
#include "zeus/dbc/writer.hpp"

namespace zeus::dbc {
namespace {

namespace fs = std::filesystem;

// Deliberately invalid files and the first strict error they must give.
const std::map<std::string, std::string> kInvalid = {
    {"bad_message_length.dbc",
     "bad_message_length.dbc:40:2: signal 'Signal1' (start bit 8, length 1, little endian) does "
     "not fit in message 'Message1' of 1 bytes"},
    {"issue_63.dbc",
     "issue_63.dbc:40:2: signal 'MaxRes' overlaps signal 'HtrRes' in message "
     "'AFT1PSI2'"},
};

std::vector<fs::path> corpus_files() {
  std::vector<fs::path> files;
  for (const char* sub : {"cantools", "opendbc_gm"}) {
    const fs::path dir = test::corpus_dir(sub);
    if (!fs::is_directory(dir)) continue;
    for (const auto& entry : fs::directory_iterator(dir)) {
      std::string ext = entry.path().extension().string();
      for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      if (ext == ".dbc") files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

void expect_round_trip(const Database& db, const fs::path& file) {
  const std::string text = write_string(db);
  ParseOptions options;
  options.strict = false;
  options.file_name = file.string() + " (rewritten)";
  const ParseResult again = parse_string(text, options);
  ASSERT_TRUE(again.ok()) << again.error_message();
  EXPECT_TRUE(again.value() == db) << file << " changed through the writer";
  EXPECT_EQ(write_string(again.value()), text) << file;
}

TEST(DbcCorpus, EveryFileLoadsAndRoundTrips) {
  ZEUS_REQUIRE_CORPUS(test::corpus_dir("cantools"));
  const auto files = corpus_files();
  ASSERT_GE(files.size(), 80U);
  std::size_t messages = 0;
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    const ParseResult strict = parse_file(file);
    auto invalid = kInvalid.find(file.filename().string());
    if (invalid != kInvalid.end()) {
      ASSERT_FALSE(strict.ok());
      const std::string first = strict.errors.front().to_string();
      EXPECT_TRUE(first.ends_with(invalid->second)) << first;
      ParseOptions lenient;
      lenient.strict = false;
      const ParseResult loose = parse_file(file, lenient);
      ASSERT_TRUE(loose.ok()) << loose.error_message();
      EXPECT_FALSE(loose.warnings.empty());
      expect_round_trip(loose.value(), file);
      continue;
    }
    ASSERT_TRUE(strict.ok()) << strict.error_message();
    messages += strict.value().messages.size();
    expect_round_trip(strict.value(), file);
  }
  EXPECT_GT(messages, 500U);
}

Database load(const char* sub, const char* name) {
  ParseResult r = parse_file(test::corpus_dir(sub) / name);
  EXPECT_TRUE(r.ok()) << r.error_message();
  return r.ok() ? std::move(*r.database) : Database{};
}

std::vector<std::uint8_t> bytes(std::initializer_list<int> list) {
  std::vector<std::uint8_t> v;
  for (int b : list) v.push_back(static_cast<std::uint8_t>(b));
  return v;
}

// Physical (or choice) values by signal name, only present signals.
std::map<std::string, DecodedSignal> decode_named(const Message& m,
                                                  const std::vector<std::uint8_t>& payload) {
  std::map<std::string, DecodedSignal> out;
  const auto values = decode(m, payload);
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (values[i].present) out[m.signals[i].name] = values[i];
  }
  return out;
}

std::vector<std::uint8_t> encode_named(const Message& m,
                                       const std::vector<SignalAssignment>& values) {
  EncodeOptions options;
  options.strict = true;
  auto frame = encode_frame(m, values, options);
  EXPECT_TRUE(frame.ok()) << (frame.ok() ? "" : frame.error_message());
  if (!frame.ok()) return {};
  return {frame->data.begin(), frame->data.begin() + frame->len};
}

TEST(DbcGolden, MotohawkDecodesAndEncodesAsCantools) {
  ZEUS_REQUIRE_CORPUS(test::corpus_dir("cantools"));
  const Database db = load("cantools", "motohawk.dbc");
  const Message& m = *db.find_message(0x1F0, false);
  const auto d = decode_named(m, bytes({0x80, 0x4A, 0x0F, 0, 0, 0, 0, 0}));
  EXPECT_EQ(m.find_signal("Enable")->choice_label(d.at("Enable").raw_bits), "Enabled");
  EXPECT_EQ(d.at("AverageRadius").physical, 0.0);
  EXPECT_NEAR(d.at("Temperature").physical, 255.92, 1e-9);
  // cantools test_motohawk_encode_decode.
  EXPECT_EQ(encode_named(m, {{"Temperature", 250.55},
                             {"AverageRadius", 3.2},
                             {"Enable", std::string_view("Enabled")}}),
            bytes({0xC0, 0x06, 0xE0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(encode_named(m, {{"Temperature", 229.53}, {"AverageRadius", 0.0}, {"Enable", 0.0}}),
            bytes({0x01, 0x00, 0x20, 0, 0, 0, 0, 0}));
}

TEST(DbcGolden, PaddingBitOrderBigEndian) {
  ZEUS_REQUIRE_CORPUS(test::corpus_dir("cantools"));
  const Database db = load("cantools", "padding_bit_order.dbc");
  struct Case {
    std::uint32_t id;
    std::vector<std::pair<const char*, std::uint64_t>> values;
    std::vector<std::uint8_t> encoded;
  };
  // cantools test_padding_bit_order.
  const std::vector<Case> cases = {
      {1,
       {{"B", 1}, {"A", 0x2c9}, {"D", 0}, {"C", 0x2c9}},
       bytes({0x82, 0xc9, 0x00, 0x00, 0x02, 0xc9, 0x00, 0x00})},
      {2,
       {{"E", 1}, {"F", 0x2c9}, {"G", 0}, {"H", 0x2c9}},
       bytes({0x93, 0x05, 0x00, 0x00, 0x92, 0x05, 0x00, 0x00})},
      {3, {{"I", 1}, {"J", 2}, {"K", 3}}, bytes({0x21, 0x03, 0, 0, 0, 0, 0, 0})},
      {4, {{"L", 0x0123456789abcdefULL}}, bytes({0x01, 0x23, 0x45, 0x67, 0x89, 0xab, 0xcd, 0xef})},
      {5, {{"M", 0x0123456789abcdefULL}}, bytes({0xef, 0xcd, 0xab, 0x89, 0x67, 0x45, 0x23, 0x01})},
  };
  for (const Case& c : cases) {
    const Message& m = *db.find_message(c.id, false);
    std::vector<SignalAssignment> values;
    for (const auto& [name, raw] : c.values) values.push_back({name, RawValue{raw}});
    EXPECT_EQ(encode_named(m, values), c.encoded) << m.name;
    const auto d = decode_named(m, c.encoded);
    for (const auto& [name, raw] : c.values) EXPECT_EQ(d.at(name).raw_bits, raw) << name;
  }
}

TEST(DbcGolden, SimpleMultiplexingSocialledge) {
  ZEUS_REQUIRE_CORPUS(test::corpus_dir("cantools"));
  const Database db = load("cantools", "socialledge.dbc");
  const Message& m = *db.find_message(200, false);
  // cantools test_socialledge_encode_decode_mux_0 / _mux_1.
  const auto mux0 = bytes({0x10, 0x00, 0x14, 0xe0, 0x01, '(', ' ', 0x03});
  EXPECT_EQ(encode_named(m, {{"SENSOR_SONARS_mux", 0.0},
                             {"SENSOR_SONARS_err_count", 1.0},
                             {"SENSOR_SONARS_left", 2.0},
                             {"SENSOR_SONARS_middle", 3.0},
                             {"SENSOR_SONARS_right", 4.0},
                             {"SENSOR_SONARS_rear", 5.0}}),
            mux0);
  auto d = decode_named(m, mux0);
  EXPECT_EQ(d.size(), 6U);
  EXPECT_NEAR(d.at("SENSOR_SONARS_rear").physical, 5.0, 1e-9);
  EXPECT_EQ(d.count("SENSOR_SONARS_no_filt_left"), 0U);
  const auto mux1 = bytes({'!', 0x00, 0x1e, 0x80, 0x02, '2', 0xc0, 0x03});
  d = decode_named(m, mux1);
  EXPECT_EQ(d.size(), 6U);
  EXPECT_EQ(d.at("SENSOR_SONARS_err_count").raw_bits, 2U);
  EXPECT_NEAR(d.at("SENSOR_SONARS_no_filt_rear").physical, 6.0, 1e-9);
}

TEST(DbcGolden, ExtendedMultiplexingCascade) {
  ZEUS_REQUIRE_CORPUS(test::corpus_dir("cantools"));
  const Database db = load("cantools", "multiplex_2.dbc");
  const Message& m = *db.find_message("Extended");
  // cantools test_multiplex_extended (same layout as this message).
  const std::vector<std::pair<std::vector<SignalAssignment>, std::vector<std::uint8_t>>> cases = {
      {{{"S0", 0.0}, {"S1", 2.0}, {"S4", 10000.0}, {"S6", 1.0}, {"S7", 33.0}},
       bytes({0x20, 0x10, 0x27, 0x00, 0x01, 0x21, 0x00, 0x00})},
      {{{"S0", 0.0}, {"S1", 0.0}, {"S2", 100.0}, {"S3", 5000.0}, {"S6", 2.0}, {"S8", 22.0}},
       bytes({0x00, 0x64, 0x88, 0x13, 0x02, 0x16, 0x00, 0x00})},
      {{{"S0", 1.0}, {"S5", 3.0}, {"S6", 1.0}, {"S7", 772.0}},
       bytes({0x31, 0x00, 0x00, 0x00, 0x01, 0x04, 0x03, 0x00})},
  };
  for (const auto& [values, encoded] : cases) {
    EXPECT_EQ(encode_named(m, values), encoded);
    const auto d = decode_named(m, encoded);
    EXPECT_EQ(d.size(), values.size());
    for (const SignalAssignment& v : values) {
      ASSERT_TRUE(d.count(std::string(v.signal))) << v.signal;
      EXPECT_EQ(d.at(std::string(v.signal)).physical, std::get<double>(v.value)) << v.signal;
    }
  }
}

TEST(DbcGolden, FloatSignals) {
  ZEUS_REQUIRE_CORPUS(test::corpus_dir("cantools"));
  const Database db = load("cantools", "floating_point.dbc");
  // Message1: one IEEE double LE. -2.5 = 0xC004000000000000.
  const auto dbl = bytes({0, 0, 0, 0, 0, 0, 0x04, 0xC0});
  EXPECT_EQ(encode_named(*db.find_message("Message1"), {{"Signal1", -2.5}}), dbl);
  EXPECT_EQ(decode_named(*db.find_message("Message1"), dbl).at("Signal1").physical, -2.5);
  // Message2: two IEEE floats LE. 1.0f = 0x3F800000, 100.0f = 0x42C80000.
  const auto flt = bytes({0x00, 0x00, 0x80, 0x3F, 0x00, 0x00, 0xC8, 0x42});
  EXPECT_EQ(encode_named(*db.find_message("Message2"), {{"Signal1", 1.0}, {"Signal2", 100.0}}),
            flt);
  const auto d = decode_named(*db.find_message("Message2"), flt);
  EXPECT_EQ(d.at("Signal1").physical, 1.0);
  EXPECT_EQ(d.at("Signal2").physical, 100.0);
}

TEST(DbcGolden, SignedSignals) {
  ZEUS_REQUIRE_CORPUS(test::corpus_dir("cantools"));
  const Database db = load("cantools", "signed.dbc");
  // Message63: s63 0|63@1- ; -1 sets bits 0..62.
  const auto minus_one = bytes({0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x7F});
  EXPECT_EQ(encode_named(*db.find_message("Message63"), {{"s63", RawValue{~0ULL}}}), minus_one);
  EXPECT_EQ(decode_named(*db.find_message("Message63"), minus_one).at("s63").raw_signed(), -1);
  // Message32big: s32big 7|32@0- ; -2 = 0xFFFFFFFE in bytes 0..3, MSB first.
  const auto minus_two = bytes({0xFF, 0xFF, 0xFF, 0xFE, 0, 0, 0, 0});
  EXPECT_EQ(encode_named(*db.find_message("Message32big"), {{"s32big", -2.0}}), minus_two);
  // Message63big_1: s63big 6|63@0- : MSB at byte 0 bit 6, most negative value -2^62 is only
  // that bit set.
  const auto most_negative = bytes({0x40, 0, 0, 0, 0, 0, 0, 0});
  EXPECT_EQ(
      decode_named(*db.find_message("Message63big_1"), most_negative).at("s63big").raw_signed(),
      -(std::int64_t{1} << 62));
  // Message378910: s7 1|7@1- (bits 1..7 of byte 0) all ones = -1; s8big 0|8@0- has its MSB
  // at byte 0 bit 0 and continues in byte 1 bits 7..1, so byte 0 = 0xFF makes it -128.
  const auto d =
      decode_named(*db.find_message("Message378910"), bytes({0xFF, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(d.at("s7").raw_signed(), -1);
  EXPECT_EQ(d.at("s8big").raw_signed(), -128);
}

TEST(DbcGolden, CanFdFlagsFromVFrameFormat) {
  ZEUS_REQUIRE_CORPUS(test::corpus_dir("cantools"));
  const Database db = load("cantools", "fd_test.dbc");
  EXPECT_TRUE(db.find_message("TestMsg_FDStd")->fd);
  EXPECT_FALSE(db.find_message("TestMsg_FDStd")->extended);
  EXPECT_TRUE(db.find_message("TestMsg_FDEx")->fd);
  EXPECT_TRUE(db.find_message("TestMsg_FDEx")->extended);
  EXPECT_FALSE(db.find_message("TestMsg_Std")->fd);  // default StandardCAN
  EXPECT_FALSE(db.find_message("TestMsg_Ex")->fd);
  const Database moto = load("cantools", "motohawk_fd.dbc");
  const Message& m = *moto.find_message(0x1F0, true);
  EXPECT_TRUE(m.fd);
  auto frame =
      encode_frame(m, std::vector<SignalAssignment>{
                          {"Temperature", 255.92}, {"AverageRadius", 0.0}, {"Enable", 1.0}});
  ASSERT_TRUE(frame.ok()) << frame.error_message();
  EXPECT_TRUE(frame->fd);
  EXPECT_TRUE(frame->extended);
  // The 804A0F... has bits no signal covers (byte 2 low nibble); encoding clears them.
  EXPECT_EQ(bytes({0x80, 0x4A, 0x00, 0, 0, 0, 0, 0}),
            std::vector<std::uint8_t>(frame->data.begin(), frame->data.begin() + 8));
}

TEST(DbcGolden, GmPowertrainLoadsWithCycleTimesAndLookups) {
  ZEUS_REQUIRE_CORPUS(test::corpus_dir("opendbc_gm"));
  const Database db = load("opendbc_gm", "gm_global_a_powertrain.dbc");
  const Message* lkas = db.find_message(384, false);
  ASSERT_NE(lkas, nullptr);
  EXPECT_EQ(lkas->name, "ASCMLKASteeringCmd");
  EXPECT_EQ(db.find_message("ASCMLKASteeringCmd"), lkas);
  EXPECT_NE(lkas->find_signal("LKASteeringCmd"), nullptr);
  EXPECT_TRUE(lkas->find_signal("LKASteeringCmd")->is_signed);
}

}  // namespace
}  // namespace zeus::dbc
