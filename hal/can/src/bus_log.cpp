#include "zeus/can/bus_log.hpp"

#include <algorithm>
#include <istream>
#include <ostream>
#include <thread>

#include "zeus/dbc/candump.hpp"

namespace zeus::can {
namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kStopCheckEvery = std::chrono::milliseconds(100);

bool stop_now(const StopRequested& stop) {
  return stop && stop();
}

}  // namespace

RecordStats record(CanBus& bus, std::ostream& out, const RecordOptions& options,
                   const StopRequested& stop) {
  RecordStats stats;
  dbc::CandumpWriter writer(out, dbc::CandumpFormat::kLog);
  const std::string interface = options.interface.empty() ? bus.name() : options.interface;
  const auto end =
      options.duration ? std::optional(Clock::now() + *options.duration) : std::nullopt;
  bool unflushed = false;
  while (!stop_now(stop)) {
    if (options.max_frames && stats.frames >= *options.max_frames) break;
    auto wait = std::chrono::duration_cast<std::chrono::nanoseconds>(kStopCheckEvery);
    if (end) {
      const auto left = *end - Clock::now();
      if (left <= Clock::duration::zero()) break;
      wait = std::min(wait, std::chrono::duration_cast<std::chrono::nanoseconds>(left));
    }
    // Poll first: while frames keep coming, write without flushing; flush once it is quiet.
    auto frame = bus.receive(std::chrono::nanoseconds::zero());
    if (!frame) {
      if (unflushed) {
        out.flush();
        unflushed = false;
      }
      frame = bus.receive(wait);
      if (!frame) continue;
    }
    writer.write(*frame, interface);
    unflushed = true;
    ++stats.frames;
    if (frame->error) ++stats.error_frames;
  }
  out.flush();
  return stats;
}

ReplayStats replay(CanBus& bus, std::istream& in, const ReplayOptions& options,
                   const StopRequested& stop) {
  ReplayStats stats;
  dbc::CandumpReader reader(in, options.source_name);
  std::optional<std::int64_t> first_stamp_ns;
  // The schedule starts when the first stamped frame goes out, not when reading starts.
  Clock::time_point start = Clock::now();
  Clock::time_point previous_due = start;
  while (!stop_now(stop)) {
    auto next = reader.next();
    if (!next) break;
    ++stats.lines;
    if (!next->ok()) {
      ++stats.bad_lines;
      if (options.on_bad_line) options.on_bad_line(next->error_message());
      continue;
    }
    const dbc::CandumpRecord& rec = next->value();
    // speed 0: no schedule, so nothing can be late.
    Clock::time_point due = options.speed > 0 ? previous_due : Clock::now();
    if (rec.has_stamp && options.speed > 0) {
      if (!first_stamp_ns) {
        first_stamp_ns = rec.frame.stamp_ns;
        start = std::max(previous_due, Clock::now());
      }
      const double offset_ns =
          static_cast<double>(rec.frame.stamp_ns - *first_stamp_ns) / options.speed;
      due = std::max(previous_due,
                     start + std::chrono::nanoseconds(static_cast<std::int64_t>(offset_ns)));
    }
    while (Clock::now() < due && !stop_now(stop)) {
      std::this_thread::sleep_until(std::min(due, Clock::now() + kStopCheckEvery));
    }
    if (stop_now(stop)) break;
    const auto late = Clock::now() - due;
    stats.max_late_ns = std::max<std::int64_t>(
        stats.max_late_ns, std::chrono::duration_cast<std::chrono::nanoseconds>(late).count());
    previous_due = due;
    switch (bus.send(rec.frame)) {
      case SendResult::kSent:
        ++stats.sent;
        break;
      case SendResult::kQueued:
        ++stats.queued;
        break;
      case SendResult::kInvalid:
        ++stats.invalid;
        if (options.on_bad_line) {
          options.on_bad_line(options.source_name + ":" + std::to_string(reader.line_number()) +
                              ": not sent: " + bus.last_error());
        }
        break;
      case SendResult::kDropped:
      case SendResult::kError:
        ++stats.dropped;
        break;
    }
  }
  return stats;
}

}  // namespace zeus::can
