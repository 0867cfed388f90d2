// What both backends share: frame validation, the bounded TX retry queue, counters, bus state
// from error frames, last error. A backend only says how to write one frame and how to receive.
#pragma once

#include <atomic>
#include <deque>
#include <mutex>
#include <string>

#include "zeus/can/can_bus.hpp"

namespace zeus::can::detail {

enum class WriteOutcome : std::uint8_t { kWritten, kFull, kFailed };

struct AtomicCounters {
  std::atomic<std::uint64_t> tx_frames{0}, tx_queued{0}, tx_retried{0}, tx_dropped{0},
      tx_enobufs{0}, tx_invalid{0}, tx_errors{0}, rx_frames{0}, rx_error_frames{0}, rx_dropped{0},
      rx_filtered{0}, rx_malformed{0}, peer_drops{0}, peers_pruned{0};
  CanCounters snapshot() const;
};

inline void bump(std::atomic<std::uint64_t>& counter, std::uint64_t by = 1) {
  counter.fetch_add(by, std::memory_order_relaxed);
}

class BusBase : public CanBus {
 public:
  BusBase(std::string uri, std::string name, const BusOptions& options);

  SendResult send(const CanFrame& frame) final;
  std::size_t flush_tx() final;
  std::size_t tx_queue_depth() const final { return tx_queue_.size(); }
  BusState state() const final { return state_.load(std::memory_order_relaxed); }
  CanCounters counters() const final { return counters_.snapshot(); }
  const std::string& uri() const final { return uri_; }
  const std::string& name() const final { return name_; }
  std::string last_error() const final;

 protected:
  // Writes one valid frame without blocking; on kFailed, set_error() says why.
  virtual WriteOutcome write_frame(const CanFrame& frame) = 0;
  // Feeds an error frame into the state; returns whether the caller should deliver it.
  bool on_error_frame(const CanFrame& frame);
  void set_error(std::string message);

  AtomicCounters counters_;
  BusOptions options_;

 private:
  void enqueue(const CanFrame& frame);

  std::string uri_;
  std::string name_;
  std::deque<CanFrame> tx_queue_;  // sender thread only
  std::atomic<BusState> state_{BusState::kErrorActive};
  mutable std::mutex error_mutex_;  // last_error_ is written by both the TX and RX side
  std::string last_error_;
};

}  // namespace zeus::can::detail
