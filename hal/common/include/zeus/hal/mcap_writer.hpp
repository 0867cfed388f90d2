// Writes MCAP files (the recording format Foxglove and ROS 2 bags use), following the published
// format specification (version 0): header, schemas and channels, messages in chunks with a
// message index per channel, then the summary (schemas, channels, statistics, chunk indexes)
// with its offsets, footer and CRCs, so indexed readers seek and streaming readers validate.
// Chunks are compressed with zstd (the default, as the mcap CLI writes) or lz4 (the LZ4 frame
// format), by Debian's libzstd and liblz4, or stored as they are. Debian ships no MCAP library,
// hence this writer.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

namespace zeus::hal {

class McapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A chunk's compression, by the names the specification gives them ("" = none).
enum class McapCompression : std::uint8_t { kNone, kZstd, kLz4 };
std::string_view to_string(McapCompression compression);  // "", "zstd", "lz4"
// "none", "zstd" or "lz4"; throws McapError naming the value and the choices otherwise.
McapCompression parse_mcap_compression(std::string_view name);

struct McapOptions {
  std::string profile = "ros2";  // the header's profile: ros2 = ROS 2 schemas and CDR payloads
  std::string library = "zeus";
  std::size_t chunk_bytes = 1 << 20;  // a chunk is closed once its records pass this
  McapCompression compression = McapCompression::kZstd;
};

class McapWriter {
 public:
  // Creates (truncates) `path`; throws McapError naming it when it cannot.
  McapWriter(const std::filesystem::path& path, McapOptions options = {});
  ~McapWriter();  // close(), errors swallowed: call close() to see them
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // A schema (e.g. "sensor_msgs/msg/PointCloud2", "ros2msg", its definition): returns its id.
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  // A channel on `topic` carrying `message_encoding` ("cdr") messages of schema `schema_id`.
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic,
                            std::string_view message_encoding,
                            const std::map<std::string, std::string>& metadata = {});
  // One message; times in nanoseconds since the epoch.
  void write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
             std::uint64_t publish_time_ns, std::span<const std::uint8_t> data);
  // Writes the last chunk, the summary and the footer; throws McapError on a write error.
  void close();

  // File size so far, the open chunk counted uncompressed (what rotation by size looks at).
  std::uint64_t bytes_written() const;
  std::uint64_t messages() const;
  const std::filesystem::path& path() const;

  struct State;

 private:
  std::unique_ptr<State> state_;
};

}  // namespace zeus::hal
