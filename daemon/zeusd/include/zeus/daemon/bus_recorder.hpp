// Records what is on the vehicle bus — frames received AND the daemon's own transmissions
// (a CAN node does not receive its own frames) — to a candump -L log (zeus_dbc's writer), so a
// drive can be replayed with `zeus-can replay` or can-utils' canplayer. Each line ends with
// candump -x's direction mark, T for zeusd's own frames and R for received ones, so a reader
// can tell what zeusd put on the bus from another sender using the same id (the envelope
// checker relies on it). Each control tick's lines are handed to a writer thread at the tick's
// end (FileWriterThread: the control thread never waits for the disk), so a crash loses what
// the writer had not yet written, normally not even that tick.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "zeus/daemon/file_writer_thread.hpp"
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
  bool active() const { return writer_ != nullptr && !failed_; }
  const std::filesystem::path& path() const { return path_; }
  std::uint64_t frames() const { return frames_; }

  // stamp_ns of the frame must be CLOCK_REALTIME (what candump writes). Frames also go to the
  // MCAP recording when one is set (set_mcap), whether or not a candump log is open.
  void write(const dbc::CanFrame& frame, FrameOrigin origin);
  void set_mcap(interface::Recorder* mcap) { mcap_ = mcap; }
  // Hands what was buffered to the writer thread. A write that failed (the disk full, the file
  // system gone, the disk too far behind) ends the recording and returns why, once — on the
  // first flush after the writer found out: a recording is evidence, never a safety input, so
  // the car is not stopped for it, but nobody may believe it still records.
  std::optional<std::string> flush();

  // "zeusd-20261213T221400Z.log" inside `directory`.
  static std::filesystem::path timestamped_path(const std::filesystem::path& directory,
                                                std::int64_t wall_ns);

 private:
  std::string interface_;
  std::filesystem::path path_;
  std::string pending_;  // this tick's lines, not yet handed to the writer
  std::uint64_t frames_ = 0;
  interface::Recorder* mcap_ = nullptr;
  // Kept after a failure until stop() or start(): joining a writer stuck in write(2) would
  // block the control thread that found the failure.
  std::unique_ptr<FileWriterThread> writer_;
  bool failed_ = false;
};

}  // namespace zeus::daemon
