// The one CAN bus interface every zeus program uses; backends are picked by URI (open_bus.hpp).
// Semantics follow Linux SocketCAN raw sockets so code tested on vbus behaves the same on vcan
// and on a real interface: a node does not receive its own frames, filters are id/mask pairs,
// error frames drive the bus state.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "zeus/dbc/can_frame.hpp"

namespace zeus::can {

using dbc::CanFrame;

// Flag bits of a filter id/mask, the same values as CAN_EFF_FLAG / CAN_RTR_FLAG in linux/can.h.
inline constexpr std::uint32_t kEffFlag = 0x80000000U;
inline constexpr std::uint32_t kRtrFlag = 0x40000000U;

// One CAN_RAW_FILTER entry: a frame matches when (frame_id & mask) == (id & mask), where
// frame_id carries kEffFlag for 29-bit frames and kRtrFlag for remote frames; `invert` matches
// the opposite (CAN_INV_FILTER). A frame is received when any filter matches.
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
  bool invert = false;

  // Only 11-bit frames whose id matches under `mask` (extended frames never match).
  static constexpr CanFilter standard(std::uint32_t id, std::uint32_t mask = 0x7FF) {
    return {id & 0x7FFU, (mask & 0x7FFU) | kEffFlag, false};
  }
  // Only 29-bit frames whose id matches under `mask`.
  static constexpr CanFilter extended(std::uint32_t id, std::uint32_t mask = 0x1FFFFFFF) {
    return {(id & 0x1FFFFFFFU) | kEffFlag, (mask & 0x1FFFFFFFU) | kEffFlag, false};
  }
  bool matches(const CanFrame& frame) const;
  friend bool operator==(const CanFilter&, const CanFilter&) = default;
};

// Kernel-style id word of a frame (id | kEffFlag | kRtrFlag), what filters compare against.
std::uint32_t filter_word(const CanFrame& frame);
// Whether any filter matches; an empty list passes nothing (CAN_RAW_FILTER with zero entries).
bool passes(std::span<const CanFilter> filters, const CanFrame& frame);

// ISO 11898 fault confinement, as reported by the controller through error frames.
enum class BusState : std::uint8_t { kErrorActive, kErrorWarning, kErrorPassive, kBusOff };
const char* to_string(BusState state);

enum class SendResult : std::uint8_t {
  kSent,     // handed to the kernel / to every reachable peer
  kQueued,   // TX queue full (ENOBUFS/EAGAIN): kept in the bounded retry queue, sent later
  kDropped,  // not sent and not queued (retry queue disabled); counted in tx_dropped
  kInvalid,  // the frame itself is wrong (id/len/FD on a classic bus); see last_error()
  kError,    // I/O error (interface down, bus-off: ENETDOWN); see last_error()
};
const char* to_string(SendResult result);

// Monotonic counters since open. All backends fill the common ones; the rest say which.
struct CanCounters {
  std::uint64_t tx_frames = 0;        // frames accepted by the kernel / delivered to peers
  std::uint64_t tx_queued = 0;        // send() calls answered kQueued
  std::uint64_t tx_retried = 0;       // queued frames later sent successfully
  std::uint64_t tx_dropped = 0;       // frames given up: retry queue overflow (oldest first)
  std::uint64_t tx_enobufs = 0;       // ENOBUFS/EAGAIN answers from the kernel (incl. retries)
  std::uint64_t tx_invalid = 0;       // send() calls answered kInvalid
  std::uint64_t tx_errors = 0;        // send() calls answered kError
  std::uint64_t rx_frames = 0;        // data/remote frames returned by receive()
  std::uint64_t rx_error_frames = 0;  // error frames seen (decoded into the bus state)
  std::uint64_t rx_dropped = 0;       // socketcan: kernel RX overflow (SO_RXQ_OVFL)
  std::uint64_t rx_filtered = 0;      // vbus: frames discarded by this node's filters
  std::uint64_t rx_malformed = 0;     // datagrams/frames of the wrong size or content
  std::uint64_t peer_drops = 0;       // vbus: deliveries skipped because a peer's queue was full
  std::uint64_t peers_pruned = 0;     // vbus: dead peers removed (crashed node, stale socket)
};

struct BusOptions {
  // Frames kept for retry when the kernel TX queue is full; 0 disables retrying. When full the
  // OLDEST queued frame is dropped: a control loop's newest command is the one that matters.
  std::size_t tx_retry_capacity = 32;
  // Return error frames from receive() (they always update state() and the counters).
  bool deliver_error_frames = false;
};

class CanBus {
 public:
  virtual ~CanBus() = default;
  CanBus() = default;
  CanBus(const CanBus&) = delete;
  CanBus& operator=(const CanBus&) = delete;

  // Never blocks. Flushes the retry queue first (oldest first) so frame order is kept.
  virtual SendResult send(const CanFrame& frame) = 0;
  // Retries queued frames without sending a new one; returns how many are still queued.
  virtual std::size_t flush_tx() = 0;
  virtual std::size_t tx_queue_depth() const = 0;

  // Next frame that passes the filters, waiting at most `timeout` (0 = just poll). stamp_ns is
  // the receive time, CLOCK_REALTIME in ns (like candump): the kernel's SO_TIMESTAMPNS on
  // socketcan, the moment the frame was put on the bus on vbus (as vcan does).
  virtual std::optional<CanFrame> receive(std::chrono::nanoseconds timeout) = 0;

  // Replaces the filters (empty = receive nothing, like CAN_RAW_FILTER with zero entries).
  virtual void set_filters(std::span<const CanFilter> filters) = 0;
  // Back to the default: every frame.
  virtual void accept_all() = 0;

  virtual BusState state() const = 0;
  virtual CanCounters counters() const = 0;
  // Readable when receive(0) may return a frame (may wake spuriously; drain until nullopt).
  virtual int fd() const = 0;
  // Whether CAN FD frames can be sent (socketcan: interface MTU 72; vbus: always).
  virtual bool fd_capable() const = 0;
  // The URI this bus was opened with, and a short name for logs ("vcan0", "bench").
  virtual const std::string& uri() const = 0;
  virtual const std::string& name() const = 0;
  // Why the last kInvalid/kError happened (empty when none yet).
  virtual std::string last_error() const = 0;
};

// Checks a frame against the CAN rules: id range, length, FD lengths, remote frames classic.
// Returns an empty string when valid, else what is wrong (naming the field and value).
std::string validate_frame(const CanFrame& frame, bool fd_capable);

}  // namespace zeus::can
