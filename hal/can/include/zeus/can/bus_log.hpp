// Record a bus to a candump -L log and replay a log onto a bus at its original timing. The
// text format itself is zeus_dbc's (zeus/dbc/candump.hpp); this only moves frames and time.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>

#include "zeus/can/can_bus.hpp"

namespace zeus::can {

// Returns true when the caller wants the loop to end (checked at least every 100 ms).
using StopRequested = std::function<bool()>;

struct RecordOptions {
  std::optional<std::uint64_t> max_frames;           // stop after this many frames
  std::optional<std::chrono::nanoseconds> duration;  // stop after this long
  std::string interface;  // the interface column; default: the bus name ("vcan0", "bench")
};

struct RecordStats {
  std::uint64_t frames = 0;        // lines written (data, remote and error frames)
  std::uint64_t error_frames = 0;  // of which error frames (record the bus with
                                   // deliver_error_frames to get them)
};

// Lines are flushed whenever the bus goes quiet, so a killed recorder loses at most the
// frames of the current burst.
RecordStats record(CanBus& bus, std::ostream& out, const RecordOptions& options,
                   const StopRequested& stop);

struct ReplayOptions {
  double speed = 1.0;             // 2 = twice as fast; 0 = as fast as the bus accepts
  std::string source_name = "-";  // for error messages
  // Called for each line that cannot be replayed ("file:line:col: why"); replay continues.
  std::function<void(const std::string&)> on_bad_line;
};

struct ReplayStats {
  std::uint64_t lines = 0;
  std::uint64_t sent = 0;     // kSent
  std::uint64_t queued = 0;   // kQueued (in the retry queue when replay ended: see flush_tx)
  std::uint64_t dropped = 0;  // kDropped / kError
  std::uint64_t invalid = 0;  // kInvalid (e.g. an FD frame onto a classic bus)
  std::uint64_t bad_lines = 0;
  std::int64_t max_late_ns = 0;  // worst lateness of a frame against its scheduled time
};

// Frame i is sent at start + (stamp_i - stamp_0) / speed on the monotonic clock, as absolute
// deadlines so sleeps never accumulate drift. Stamps that go backwards are sent at once.
// Logs written with candump -td (delta stamps) are not supported: use -L, -ta, -tz or -tA.
ReplayStats replay(CanBus& bus, std::istream& in, const ReplayOptions& options,
                   const StopRequested& stop);

}  // namespace zeus::can
