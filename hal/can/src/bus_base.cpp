#include "bus_base.hpp"

#include "zeus/can/error_frame.hpp"

namespace zeus::can::detail {

CanCounters AtomicCounters::snapshot() const {
  const auto get = [](const std::atomic<std::uint64_t>& c) {
    return c.load(std::memory_order_relaxed);
  };
  CanCounters out;
  out.tx_frames = get(tx_frames);
  out.tx_queued = get(tx_queued);
  out.tx_retried = get(tx_retried);
  out.tx_dropped = get(tx_dropped);
  out.tx_enobufs = get(tx_enobufs);
  out.tx_invalid = get(tx_invalid);
  out.tx_errors = get(tx_errors);
  out.rx_frames = get(rx_frames);
  out.rx_error_frames = get(rx_error_frames);
  out.rx_dropped = get(rx_dropped);
  out.rx_filtered = get(rx_filtered);
  out.rx_malformed = get(rx_malformed);
  out.peer_drops = get(peer_drops);
  out.peers_pruned = get(peers_pruned);
  return out;
}

BusBase::BusBase(std::string uri, std::string name, const BusOptions& options)
    : options_(options), uri_(std::move(uri)), name_(std::move(name)) {}

SendResult BusBase::send(const CanFrame& frame) {
  if (std::string why = validate_frame(frame, fd_capable()); !why.empty()) {
    bump(counters_.tx_invalid);
    set_error(name_ + ": invalid frame: " + why);
    return SendResult::kInvalid;
  }
  // Anything still queued goes first, so the kernel sees frames in the order they were sent.
  if (flush_tx() > 0) {
    enqueue(frame);
    bump(counters_.tx_queued);
    return SendResult::kQueued;
  }
  switch (write_frame(frame)) {
    case WriteOutcome::kWritten:
      bump(counters_.tx_frames);
      return SendResult::kSent;
    case WriteOutcome::kFull:
      bump(counters_.tx_enobufs);
      if (options_.tx_retry_capacity == 0) {
        bump(counters_.tx_dropped);
        return SendResult::kDropped;
      }
      enqueue(frame);
      bump(counters_.tx_queued);
      return SendResult::kQueued;
    case WriteOutcome::kFailed:
      bump(counters_.tx_errors);
      return SendResult::kError;
  }
  return SendResult::kError;
}

std::size_t BusBase::flush_tx() {
  while (!tx_queue_.empty()) {
    const WriteOutcome outcome = write_frame(tx_queue_.front());
    if (outcome == WriteOutcome::kFull) {
      bump(counters_.tx_enobufs);
      break;
    }
    if (outcome == WriteOutcome::kWritten) {
      bump(counters_.tx_frames);
      bump(counters_.tx_retried);
    } else {
      bump(counters_.tx_dropped);  // interface gone: queued frames cannot be delivered
    }
    tx_queue_.pop_front();
  }
  return tx_queue_.size();
}

void BusBase::enqueue(const CanFrame& frame) {
  if (tx_queue_.size() >= options_.tx_retry_capacity) {
    tx_queue_.pop_front();  // the oldest frame is the stalest command
    bump(counters_.tx_dropped);
  }
  tx_queue_.push_back(frame);
}

bool BusBase::on_error_frame(const CanFrame& frame) {
  bump(counters_.rx_error_frames);
  state_.store(next_bus_state(state_.load(std::memory_order_relaxed), frame),
               std::memory_order_relaxed);
  return options_.deliver_error_frames;
}

void BusBase::set_error(std::string message) {
  const std::lock_guard lock(error_mutex_);
  last_error_ = std::move(message);
}

std::string BusBase::last_error() const {
  const std::lock_guard lock(error_mutex_);
  return last_error_;
}

}  // namespace zeus::can::detail
