#include "zeus/bench/console.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>

namespace zeus::bench {

Console::Console() : terminal_(::isatty(STDOUT_FILENO) == 1) {}

void Console::open_log(const std::filesystem::path& path) {
  std::lock_guard lock(mutex_);
  log_.open(path, std::ios::app);
  log_ << early_;
  log_.flush();
  early_.clear();
}

void Console::write_out(std::string_view text) {
  if (lost_) return;
  while (!text.empty()) {
    const ssize_t n = ::write(STDOUT_FILENO, text.data(), text.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {  // EPIPE, EIO (the terminal hung up), ...: stdout is gone for good
      lost_ = true;
      return;
    }
    text.remove_prefix(static_cast<std::size_t>(n));
  }
}

void Console::erase_block() {
  if (block_lines_ > 0) write_out(fmt::format("\033[{}F\033[J", block_lines_));
  block_lines_ = 0;
}

void Console::to_log(const std::string& text) {
  if (log_.is_open()) {
    log_ << text;
    log_.flush();
  } else {
    early_ += text;
  }
}

void Console::line(std::string_view text) {
  std::lock_guard lock(mutex_);
  erase_block();
  std::string out(text);
  out += '\n';
  write_out(out);
  to_log(out);
}

void Console::tagged(std::string_view colour, std::string_view text) {
  std::lock_guard lock(mutex_);
  erase_block();
  const auto out = fmt::format("[bench] {}\n", text);
  write_out(terminal_ ? fmt::format("\033[{}m[bench]\033[0m {}\n", colour, text) : out);
  to_log(out);
}

void Console::say(std::string_view text) {
  tagged("1", text);
}

void Console::warn(std::string_view text) {
  tagged("1;33", text);
}

void Console::draw_block(const std::string& block) {
  std::lock_guard lock(mutex_);
  erase_block();
  write_out(block);
  block_lines_ = static_cast<int>(std::count(block.begin(), block.end(), '\n'));
}

}  // namespace zeus::bench
