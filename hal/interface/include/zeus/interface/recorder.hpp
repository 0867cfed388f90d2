// Records what is published on the zeus DDS domain into MCAP files: every rt/ topic whose type
// is a known ROS 2 type (ros2_schemas.hpp) is found through DDS discovery, read as the
// serialized CDR the writer sent (no decoding, so a sample is stored byte for byte) and written
// with its ROS 2 schema; files rotate by size (<dir>/<prefix>_000.mcap, _001, ...). What
// zeusd's --record-mcap and zeus-record run.
#pragma once

#include <dds/dds.h>

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "zeus/dbc/can_frame.hpp"
#include "zeus/hal/mcap_writer.hpp"
#include "zeus/interface/dds_config.hpp"

namespace zeus::interface {

struct RecorderConfig {
  std::filesystem::path dir;
  std::string prefix = "zeus";
  std::uint64_t rotate_bytes = 512ull << 20;  // a new file once one passes this
  hal::McapCompression compression = hal::McapCompression::kZstd;  // of every chunk
  DdsConfig dds;  // the domain to record (its own participant)
};

struct RecorderStats {
  std::uint64_t messages = 0;
  std::uint64_t bytes = 0;
  std::map<std::string, std::uint64_t> per_topic;
  std::vector<std::filesystem::path> files;
  std::uint64_t can_frames_dropped = 0;  // handed over while kMaxPendingCanFrames were waiting
};

class Recorder {
 public:
  // Creates the directory and the first file, joins the domain; throws McapError / DdsError.
  explicit Recorder(RecorderConfig config);
  ~Recorder();  // stop()
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // A CAN frame on `bus` (channel can/<bus>, JSON messages with a JSON schema: id, flags, data,
  // direction T for the recorder's owner's own frames, R for received ones). Thread-safe, and
  // safe on a real-time thread: the frame is queued (no allocation after a bus's first frame,
  // one short priority-inheriting lock) and the recorder's thread encodes, compresses and
  // writes it within its next wait (≤ 100 ms). More than kMaxPendingCanFrames waiting are
  // dropped and counted (stats().can_frames_dropped): a recording never holds up its owner.
  void record_can_frame(std::string_view bus, const dbc::CanFrame& frame, bool sent);
  static constexpr std::size_t kMaxPendingCanFrames = 16384;

  // Stops recording and closes the file (summary and footer written); errors are thrown.
  void stop();
  RecorderStats stats() const;

  struct State;

 private:
  std::unique_ptr<State> state_;
  std::thread thread_;
};

}  // namespace zeus::interface
