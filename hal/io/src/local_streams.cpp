// file: replay and pty: pairs. Regular files cannot be epolled, so the pollable fd is an
// eventfd (fast: always ready until the end) or a timerfd (realtime: paced at the baud rate).
#include <fcntl.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>

#include "fd.hpp"
#include "streams.hpp"
#include "zeus/hal/clock.hpp"
#include "zeus/io/serial.hpp"

namespace zeus::io::detail {
namespace {

constexpr std::int64_t kPaceTickNs = 5'000'000;  // realtime replay releases bytes every 5 ms

class FileStream final : public ByteStream {
 public:
  explicit FileStream(const hal::Uri& uri) : ByteStream(uri.text), path_(uri.rest) {
    if (path_.empty()) throw IoError(uri.problem("expected file:PATH"));
    file_.reset(::open(path_.c_str(), O_RDONLY | O_CLOEXEC));
    if (!file_.valid()) throw IoError(uri.problem("open " + path_ + ": " + errno_text()));
    const auto rate = uri.string("rate").value_or("fast");
    if (rate != "fast" && rate != "realtime") {
      throw IoError(uri.problem("option rate=" + rate + " must be fast or realtime"));
    }
    realtime_ = rate == "realtime";
    loop_ = uri.integer("loop").value_or(0) != 0;
    const auto baud = uri.integer("baud").value_or(115200);
    if (baud < 300 || baud > 100'000'000) {
      throw IoError(uri.problem("option baud=" + std::to_string(baud) + " must be 300..100000000"));
    }
    bytes_per_s_ = static_cast<double>(baud) / 10.0;  // 8N1: ten bits on the wire per byte
    if (realtime_) {
      signal_ = make_timer(uri.text);
      arm_timer(signal_.get(), kPaceTickNs, kPaceTickNs);
      start_ns_ = hal::monotonic_ns();
    } else {
      signal_.reset(eventfd(1, EFD_NONBLOCK | EFD_CLOEXEC));
      if (!signal_.valid()) throw IoError(uri.problem("eventfd: " + errno_text()));
    }
  }

  int fd() const override { return signal_.get(); }
  std::string endpoint() const override { return path_; }
  bool connected() const override { return !finished_; }

  ReadResult read(std::span<std::uint8_t> out) override {
    if (finished_) return {0, ReadStatus::kEndOfStream};
    std::size_t allowed = out.size();
    if (realtime_) {
      drain_timer(signal_.get());
      const double elapsed_s = static_cast<double>(hal::monotonic_ns() - start_ns_) * 1e-9;
      const auto budget = static_cast<std::uint64_t>(elapsed_s * bytes_per_s_);
      if (budget <= released_) return {0, ReadStatus::kWouldBlock};
      allowed = static_cast<std::size_t>(std::min<std::uint64_t>(budget - released_, allowed));
    }
    const ssize_t n = ::read(file_.get(), out.data(), allowed);
    if (n < 0) {
      if (errno == EINTR) return {0, ReadStatus::kWouldBlock};
      throw IoError(uri() + ": read " + path_ + ": " + errno_text());
    }
    if (n == 0) {
      if (loop_ && released_ > 0) {
        ::lseek(file_.get(), 0, SEEK_SET);
        return {0, ReadStatus::kWouldBlock};
      }
      finish();
      return {0, ReadStatus::kEndOfStream};
    }
    released_ += static_cast<std::uint64_t>(n);
    return {static_cast<std::size_t>(n), ReadStatus::kData};
  }

  std::size_t write(std::span<const std::uint8_t>) override { return 0; }

 private:
  void finish() {
    finished_ = true;
    // Leave the fd readable so a poller wakes, reads kEndOfStream and stops.
    if (realtime_) {
      signal_.reset(eventfd(1, EFD_NONBLOCK | EFD_CLOEXEC));
    }
  }

  std::string path_;
  Fd file_;
  Fd signal_;
  bool realtime_ = false;
  bool loop_ = false;
  bool finished_ = false;
  double bytes_per_s_ = 11520.0;
  std::int64_t start_ns_ = 0;
  std::uint64_t released_ = 0;
};

class PtyStream final : public ByteStream {
 public:
  explicit PtyStream(const hal::Uri& uri) : ByteStream(uri.text), link_(uri.rest) {
    master_.reset(posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC));
    if (!master_.valid()) throw IoError(uri.problem("posix_openpt: " + errno_text()));
    if (grantpt(master_.get()) != 0 || unlockpt(master_.get()) != 0) {
      throw IoError(uri.problem("grantpt/unlockpt: " + errno_text()));
    }
    char name[128] = {};
    if (ptsname_r(master_.get(), name, sizeof name) != 0) {
      throw IoError(uri.problem("ptsname: " + errno_text()));
    }
    slave_path_ = name;
    // Holding the slave open keeps the line raw and the master writable while the reader
    // (re)opens it; without it the master reads EIO whenever no reader is attached.
    slave_.reset(::open(slave_path_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC));
    if (!slave_.valid()) {
      throw IoError(uri.problem("open " + slave_path_ + ": " + errno_text()));
    }
    configure_raw(slave_.get(), baud_to_speed(uri.integer("baud").value_or(115200), uri.name()),
                  uri.text);
    if (!link_.empty()) {
      struct stat st {};
      if (::lstat(link_.c_str(), &st) == 0 && !S_ISLNK(st.st_mode)) {
        throw IoError(uri.problem(link_ + " exists and is not a symlink"));
      }
      ::unlink(link_.c_str());
      if (::symlink(slave_path_.c_str(), link_.c_str()) != 0) {
        throw IoError(uri.problem("symlink " + link_ + ": " + errno_text()));
      }
    }
  }
  ~PtyStream() override {
    if (!link_.empty()) ::unlink(link_.c_str());
  }

  int fd() const override { return master_.get(); }
  std::string endpoint() const override { return link_.empty() ? slave_path_ : link_; }

  ReadResult read(std::span<std::uint8_t> out) override {
    const ssize_t n = ::read(master_.get(), out.data(), out.size());
    if (n > 0) return {static_cast<std::size_t>(n), ReadStatus::kData};
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) {
      return {0, ReadStatus::kWouldBlock};
    }
    return {0, ReadStatus::kEndOfStream};
  }

  std::size_t write(std::span<const std::uint8_t> data) override {
    const ssize_t n = ::write(master_.get(), data.data(), data.size());
    return n > 0 ? static_cast<std::size_t>(n) : 0;
  }

 private:
  std::string link_;
  std::string slave_path_;
  Fd master_;
  Fd slave_;
};

}  // namespace

std::unique_ptr<ByteStream> open_file(const hal::Uri& uri) {
  return std::make_unique<FileStream>(uri);
}
std::unique_ptr<ByteStream> open_pty(const hal::Uri& uri) {
  return std::make_unique<PtyStream>(uri);
}

}  // namespace zeus::io::detail
