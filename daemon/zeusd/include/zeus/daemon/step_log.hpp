// What a control step has to say, said after it: the step only collects its log lines (a
// bounded list), and whoever held the step mutex emits them once the frames went out and the
// mutex was released. A slow stderr (a full pipe, a stalled journal) then never lengthens a
// step, and with the async logger (logging.hpp) it does not block the thread either.
#pragma once

#include <fmt/format.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace zeus::daemon {

enum class LogLevel : std::uint8_t { kInfo, kWarn, kError, kCritical };

struct LogLine {
  LogLevel level = LogLevel::kInfo;
  std::string text;
};

class StepLog {
 public:
  static constexpr std::size_t kMaxLines = 256;  // per step; more are counted, not kept

  template <class... Args>
  void info(fmt::format_string<Args...> format, Args&&... args) {
    add(LogLevel::kInfo, format, std::forward<Args>(args)...);
  }
  template <class... Args>
  void warn(fmt::format_string<Args...> format, Args&&... args) {
    add(LogLevel::kWarn, format, std::forward<Args>(args)...);
  }
  template <class... Args>
  void error(fmt::format_string<Args...> format, Args&&... args) {
    add(LogLevel::kError, format, std::forward<Args>(args)...);
  }
  template <class... Args>
  void critical(fmt::format_string<Args...> format, Args&&... args) {
    add(LogLevel::kCritical, format, std::forward<Args>(args)...);
  }

  // The collected lines (and how many did not fit), leaving the log empty: take them under the
  // step mutex, emit() them after releasing it.
  struct Batch {
    std::vector<LogLine> lines;
    std::uint64_t dropped = 0;
  };
  Batch take();
  static void emit(const Batch& batch);

 private:
  template <class... Args>
  void add(LogLevel level, fmt::format_string<Args...> format, Args&&... args) {
    if (lines_.size() >= kMaxLines) {
      ++dropped_;
      return;
    }
    lines_.push_back({level, fmt::format(format, std::forward<Args>(args)...)});
  }

  std::vector<LogLine> lines_;
  std::uint64_t dropped_ = 0;
};

}  // namespace zeus::daemon
