#include "zeus/daemon/file_writer_thread.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "zeus/hal/config_error.hpp"

namespace zeus::daemon {

FileWriterThread::FileWriterThread(const std::filesystem::path& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw hal::ConfigError(
        fmt::format("{}: cannot open for writing: {}", path.string(), std::strerror(errno)));
  }
  thread_ = std::thread([this] { run(); });
}

FileWriterThread::~FileWriterThread() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_one();
  thread_.join();
  ::close(fd_);
}

bool FileWriterThread::submit(std::string& bytes) {
  if (bytes.empty()) return !error_.has_value();
  {
    std::lock_guard lock(mutex_);
    if (error_) return false;
    if (queued_bytes_ + bytes.size() > kMaxQueuedBytes) {
      error_ = fmt::format("the disk fell more than {} MiB behind", kMaxQueuedBytes >> 20);
      queue_.clear();
      queued_bytes_ = 0;
      drained_.notify_all();
      return false;
    }
    queued_bytes_ += bytes.size();
    queue_.push_back(std::move(bytes));
  }
  bytes.clear();
  wake_.notify_one();
  return true;
}

std::optional<std::string> FileWriterThread::error() const {
  std::lock_guard lock(mutex_);
  return error_;
}

void FileWriterThread::drain() {
  std::unique_lock lock(mutex_);
  drained_.wait(lock, [&] { return error_.has_value() || (queue_.empty() && !writing_); });
}

void FileWriterThread::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
    if (queue_.empty() || error_) {
      if (stopping_) return;
      continue;
    }
    std::string buffer = std::move(queue_.front());
    queue_.pop_front();
    queued_bytes_ -= buffer.size();
    writing_ = true;
    lock.unlock();
    std::size_t done = 0;
    int err = 0;
    while (done < buffer.size()) {
      const ssize_t n = ::write(fd_, buffer.data() + done, buffer.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        err = n < 0 ? errno : ENOSPC;  // write(2) returning 0 for a regular file: no room
        break;
      }
      done += static_cast<std::size_t>(n);
    }
    lock.lock();
    writing_ = false;
    if (err != 0) {
      error_ = std::strerror(err);
      queue_.clear();
      queued_bytes_ = 0;
    }
    if (error_ || queue_.empty()) drained_.notify_all();
  }
}

}  // namespace zeus::daemon
