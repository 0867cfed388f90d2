// The MCAP writer's chunk compressions, read back by the ecosystem's reader: the same messages
// written with none, zstd and lz4 over many small chunks, each file opened by @mcap/core (CRCs
// of the uncompressed records, indexes, statistics) with Foxglove's decompressors, every message
// decoded, and the compressed files smaller than the plain one.
#include "zeus/hal/mcap_writer.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "node_mcap.hpp"
#include "zeus/testing/error_of.hpp"

namespace zeus::hal {
namespace {

// A CDR (little-endian, XCDR1) std_msgs/msg/String: encapsulation header, length with the NUL.
std::vector<std::uint8_t> cdr_string(const std::string& text) {
  std::vector<std::uint8_t> out = {0x00, 0x01, 0x00, 0x00};
  const auto n = static_cast<std::uint32_t>(text.size() + 1);
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(n >> (8 * i)));
  out.insert(out.end(), text.begin(), text.end());
  out.push_back(0);
  return out;
}

std::filesystem::path write_file(const std::filesystem::path& dir, McapCompression compression,
                                 int messages) {
  const auto path =
      dir / ("writer_" +
             std::string(compression == McapCompression::kNone ? "none" : to_string(compression)) +
             ".mcap");
  McapOptions options;
  options.compression = compression;
  options.chunk_bytes = 4096;  // many chunks
  McapWriter writer(path, options);
  const auto text = writer.add_schema("std_msgs/msg/String", "ros2msg", "string data\n");
  const auto json = writer.add_schema("Counter", "jsonschema",
                                      R"({"type":"object","properties":{"n":{"type":"integer"}}})");
  const auto chatter = writer.add_channel(text, "/chatter", "cdr");
  const auto counter = writer.add_channel(json, "/counter", "json");
  for (int i = 0; i < messages; ++i) {
    const std::uint64_t t =
        1'700'000'000'000'000'000ull + static_cast<std::uint64_t>(i) * 1'000'000;
    writer.write(chatter, static_cast<std::uint32_t>(i), t, t,
                 cdr_string("message " + std::to_string(i) + std::string(100, 'x')));
    const std::string n = R"({"n":)" + std::to_string(i) + "}";
    writer.write(counter, static_cast<std::uint32_t>(i), t, t,
                 {reinterpret_cast<const std::uint8_t*>(n.data()), n.size()});
  }
  writer.close();
  return path;
}

TEST(McapWriter, EveryCompressionOpensInTheEcosystemsReader) {
  std::string why;
  const auto modules = zeus::testing::mcap_node_modules(why);
  if (modules.empty()) GTEST_SKIP() << why;
  const auto dir = std::filesystem::path(ZEUS_BINARY_DIR) / "tests" / "mcap_writer";
  std::filesystem::create_directories(dir);
  constexpr int kMessages = 2000;
  std::map<std::string, std::uintmax_t> sizes;
  for (const auto compression :
       {McapCompression::kNone, McapCompression::kZstd, McapCompression::kLz4}) {
    const std::string name =
        compression == McapCompression::kNone ? "none" : std::string(to_string(compression));
    const auto path = write_file(dir, compression, kMessages);
    sizes[name] = std::filesystem::file_size(path);
    std::string report;
    ASSERT_EQ(zeus::testing::check_mcap(modules, {path}, dir / (name + ".json"), report), 0)
        << name << ": " << report;
    const auto summary = nlohmann::json::parse(report);
    EXPECT_EQ(summary["topics"].value("/chatter", 0), kMessages) << report;
    EXPECT_EQ(summary["topics"].value("/counter", 0), kMessages) << report;
    EXPECT_GT(summary["compression"].value(name, 0), 10) << name << " chunks: " << report;
    EXPECT_EQ(summary["compression"].size(), 1u) << report;
    EXPECT_EQ(summary["first"]["/counter"].value("n", -1), 0) << report;
    EXPECT_EQ(summary["first"]["/chatter"].value("data", "").substr(0, 9), "message 0") << report;
  }
  EXPECT_LT(sizes["zstd"], sizes["none"] / 2);
  EXPECT_LT(sizes["lz4"], sizes["none"] / 2);
}

TEST(McapWriter, AnUnknownCompressionNamesTheChoices) {
  EXPECT_EQ(parse_mcap_compression("lz4"), McapCompression::kLz4);
  EXPECT_EQ(zeus::testing::error_of<McapError>([] { parse_mcap_compression("gzip"); }),
            "compression 'gzip' is not known (none, zstd or lz4)");
}

}  // namespace
}  // namespace zeus::hal
