// Progress through a long input file (for the decoder tools), on stderr and only when stderr is a
// terminal, so that pipes and scripts see exactly the tool's output and errors.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <istream>
#include <string>

namespace zeus::hal {

class Progress {
 public:
  // An empty path (stdin) or a file of unknown size shows nothing. `every`: the position is
  // looked at on one update call in that many (a line-by-line reader calls it per line).
  explicit Progress(std::string path, std::size_t every = 64)
      : path_(std::move(path)), every_(every) {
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
    if (due()) show(at);
  }
  // The read position of `in`, asked only on the calls that may show it.
  void update(std::istream& in) {
    if (!due()) return;
    const auto at = in.tellg();
    if (at >= 0) show(static_cast<std::uintmax_t>(at));
  }
  // Erases the line before an error message or at the end.
  void clear() {
    if (shown_ < 0) return;
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
    shown_ = -1;
  }

 private:
  bool due() { return total_ != 0 && ++calls_ % every_ == 0; }
  void show(std::uintmax_t at) {
    const int percent =
        static_cast<int>(100.0 * static_cast<double>(at) / static_cast<double>(total_));
    if (percent == shown_) return;
    shown_ = percent;
    std::fprintf(stderr, "\r%s: %d%%", path_.c_str(), percent);
    std::fflush(stderr);
  }

  static constexpr std::uintmax_t kMinBytes = 16U << 20;
  std::string path_;
  std::size_t every_;
  std::uintmax_t total_ = 0;
  std::size_t calls_ = 0;
  int shown_ = -1;
};

}  // namespace zeus::hal
