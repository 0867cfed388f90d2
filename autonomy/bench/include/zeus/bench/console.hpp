// The bench's output: every line goes to the session log, and to stdout while stdout takes it.
// A closed stdout (`./zeus bench | head -3`, a `tee` killed by Ctrl-C) is never fatal: SIGPIPE
// is ignored, the EPIPE is noted (lost() turns true, so the bench stops) and the rest, the
// stopping included, still reaches the log.
#pragma once

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <mutex>
#include <string>
#include <string_view>

namespace zeus::bench {

class Console {
 public:
  Console();
  void open_log(const std::filesystem::path& path);  // earlier lines are written into it too

  void say(std::string_view line);   // "[bench] line"
  void warn(std::string_view line);  // the same, highlighted on a terminal
  template <class... A>
  void sayf(fmt::format_string<A...> f, A&&... a) {
    say(fmt::format(f, std::forward<A>(a)...));
  }
  template <class... A>
  void warnf(fmt::format_string<A...> f, A&&... a) {
    warn(fmt::format(f, std::forward<A>(a)...));
  }
  // The live view: a block of lines redrawn in place on a terminal (not logged).
  void draw_block(const std::string& block);
  // A line for stdout and the log, as is.
  void line(std::string_view text);

  bool terminal() const { return terminal_; }
  bool lost() const { return lost_; }

 private:
  void write_out(std::string_view text);
  void erase_block();
  // Appends to the log file, or holds the text until the log is opened.
  void to_log(const std::string& text);
  // Prints one [bench] message (colour on a terminal) and logs it plain.
  void tagged(std::string_view colour, std::string_view text);
  std::mutex mutex_;
  bool terminal_ = false;
  bool lost_ = false;
  int block_lines_ = 0;
  std::string early_;
  std::ofstream log_;
};

}  // namespace zeus::bench
