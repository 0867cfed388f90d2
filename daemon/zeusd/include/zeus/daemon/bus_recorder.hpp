// Records what is on the vehicle bus — frames received AND the daemon's own transmissions
// (a CAN node does not receive its own frames) — to a candump -L log (zeus_dbc's writer), so a
// drive can be replayed with `zeus-can replay` or can-utils' canplayer. Each line ends with
// candump -x's direction mark, T for zeusd's own frames and R for received ones, so a reader
// can tell what zeusd put on the bus from another sender using the same id (the envelope
// checker relies on it). Lines are flushed per control tick, so a crash loses at most one tick.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "zeus/dbc/can_frame.hpp"

namespace zeus::interface {
class Recorder;
}

namespace zeus::daemon {

enum class FrameOrigin : std::uint8_t { kReceived, kSent };

class BusRecorder {
 public:
  explicit BusRecorder(std::string interface_name);
  ~BusRecorder();
  BusRecorder(const BusRecorder&) = delete;
  BusRecorder& operator=(const BusRecorder&) = delete;

  // Starts a new recording (closing any open one); throws hal::ConfigError naming the path.
  void start(const std::filesystem::path& path);
  void set_interface(std::string name) { interface_ = std::move(name); }
  void stop();
  bool active() const { return out_.is_open(); }
  const std::filesystem::path& path() const { return path_; }
  std::uint64_t frames() const { return frames_; }

  // stamp_ns of the frame must be CLOCK_REALTIME (what candump writes). Frames also go to the
  // MCAP recording when one is set (set_mcap), whether or not a candump log is open.
  void write(const dbc::CanFrame& frame, FrameOrigin origin);
  void set_mcap(interface::Recorder* mcap) { mcap_ = mcap; }
  // Writes out what was buffered. A write that failed (the disk full, the file system gone)
  // closes the recording and returns why, once: a recording is evidence, never a safety input,
  // so the car is not stopped for it, but nobody may believe it still records.
  std::optional<std::string> flush();

  // "zeusd-20261213T221400Z.log" inside `directory`.
  static std::filesystem::path timestamped_path(const std::filesystem::path& directory,
                                                std::int64_t wall_ns);

 private:
  std::string interface_;
  std::filesystem::path path_;
  std::ofstream out_;
  std::uint64_t frames_ = 0;
  interface::Recorder* mcap_ = nullptr;
  int failure_errno_ = 0;  // errno of the first failed write, reported by flush()
};

}  // namespace zeus::daemon
