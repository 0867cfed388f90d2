// The hand-off between a driver's reading thread and its consumer: a bounded FIFO that never
// blocks the producer. When full, the oldest item is dropped (a sensor's newest sample is the
// one worth having) and counted, so the drop shows in the driver's health.
#pragma once

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>

namespace zeus::hal {

template <class T>
class BoundedQueue {
 public:
  explicit BoundedQueue(std::size_t capacity) : capacity_(std::max<std::size_t>(capacity, 1)) {}
  BoundedQueue(const BoundedQueue&) = delete;
  BoundedQueue& operator=(const BoundedQueue&) = delete;

  // Returns how many old items were dropped to make room (0 or 1).
  std::size_t push(T item) {
    std::size_t dropped = 0;
    {
      std::lock_guard lock(mutex_);
      items_.push_back(std::move(item));
      while (items_.size() > capacity_) {
        items_.pop_front();
        ++dropped;
      }
      drops_ += dropped;
    }
    ready_.notify_one();
    return dropped;
  }

  // The oldest item, waiting up to `timeout` for one; nullopt if none came or finish() was
  // called on an empty queue.
  std::optional<T> pop(std::chrono::milliseconds timeout = std::chrono::milliseconds(0)) {
    std::unique_lock lock(mutex_);
    ready_.wait_for(lock, timeout, [&] { return !items_.empty() || finished_; });
    if (items_.empty()) return std::nullopt;
    T item = std::move(items_.front());
    items_.pop_front();
    return item;
  }

  // The producer is done (a replay ended): wakes waiting consumers; queued items stay poppable.
  void finish() {
    {
      std::lock_guard lock(mutex_);
      finished_ = true;
    }
    ready_.notify_all();
  }
  // The producer starts again (a reopened source).
  void restart() {
    std::lock_guard lock(mutex_);
    finished_ = false;
  }
  bool finished() const {
    std::lock_guard lock(mutex_);
    return finished_;
  }

  std::uint64_t drops() const {
    std::lock_guard lock(mutex_);
    return drops_;
  }
  std::size_t size() const {
    std::lock_guard lock(mutex_);
    return items_.size();
  }
  std::size_t capacity() const { return capacity_; }

 private:
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<T> items_;
  std::uint64_t drops_ = 0;
  bool finished_ = false;
};

}  // namespace zeus::hal
