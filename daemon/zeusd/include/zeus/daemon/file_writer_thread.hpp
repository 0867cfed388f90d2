// A file written by a thread of its own, so the control thread never blocks in write(2): a
// slow or throttled disk (page-cache writeback, an SD card in a car) would otherwise hold a
// 10 ms step for as long as the kernel makes the writer wait. The control thread hands over
// whole buffers; the writer drains them in order. A disk that falls behind by more than
// kMaxQueuedBytes, or a write that fails, ends the file: what was handed over after that is
// not written, and error() says why (a recording is evidence, never a safety input).
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "zeus/hal/priority_mutex.hpp"

namespace zeus::daemon {

class FileWriterThread {
 public:
  static constexpr std::size_t kMaxQueuedBytes = 16 * 1024 * 1024;

  // Opens (truncates) the file; throws hal::ConfigError naming the path when it cannot.
  explicit FileWriterThread(const std::filesystem::path& path);
  // Writes what is still queued (unless the file has failed), then closes it.
  ~FileWriterThread();
  FileWriterThread(const FileWriterThread&) = delete;
  FileWriterThread& operator=(const FileWriterThread&) = delete;

  // Queues `bytes` (left empty) for the writer; never waits for the disk. False once the file
  // has failed or would fall behind by more than kMaxQueuedBytes (error() then says why).
  bool submit(std::string& bytes);
  // Why the file ended early, once the writer or submit() has found out; empty while it is good.
  std::optional<std::string> error() const;
  // Blocks until everything submitted is written or the file has failed (for stop and tests).
  void drain();

 private:
  void run();
  std::filesystem::path path_;
  int fd_ = -1;
  mutable hal::PriorityMutex mutex_;
  std::condition_variable_any wake_;
  std::condition_variable_any drained_;
  std::deque<std::string> queue_;
  std::size_t queued_bytes_ = 0;
  bool writing_ = false;  // the writer holds a buffer it took off the queue
  bool stopping_ = false;
  std::optional<std::string> error_;
  std::thread thread_;
};

}  // namespace zeus::daemon
