// Progress through a long input file (for the decoder tools), on stderr and only when stderr is a
// terminal, so that pipes and scripts see exactly the tool's output and errors.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

namespace zeus::hal {

class Progress {
 public:
  // An empty path (stdin) or a file of unknown size shows nothing.
  explicit Progress(std::string path) : path_(std::move(path)) {
    if (path_.empty() || ::isatty(STDERR_FILENO) != 1) return;
    std::error_code ec;
    const auto size = std::filesystem::file_size(path_, ec);
    if (!ec && size >= kMinBytes) total_ = size;
  }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  ~Progress() { clear(); }

  // `at`: bytes of the file consumed so far.
  void update(std::uintmax_t at) {
    if (total_ == 0 || ++calls_ % kEvery != 0) return;
    const int percent =
        static_cast<int>(100.0 * static_cast<double>(at) / static_cast<double>(total_));
    if (percent == shown_) return;
    shown_ = percent;
    std::fprintf(stderr, "\r%s: %d%%", path_.c_str(), percent);
    std::fflush(stderr);
  }
  // Erases the line before an error message or at the end.
  void clear() {
    if (shown_ < 0) return;
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
    shown_ = -1;
  }

 private:
  static constexpr std::uintmax_t kMinBytes = 16U << 20;
  static constexpr std::size_t kEvery = 64;
  std::string path_;
  std::uintmax_t total_ = 0;
  std::size_t calls_ = 0;
  int shown_ = -1;
};

}  // namespace zeus::hal
