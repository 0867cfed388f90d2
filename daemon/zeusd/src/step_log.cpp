#include "zeus/daemon/step_log.hpp"

#include <spdlog/spdlog.h>

namespace zeus::daemon {

StepLog::Batch StepLog::take() {
  Batch batch{std::move(lines_), dropped_};
  lines_.clear();
  dropped_ = 0;
  return batch;
}

void StepLog::emit(const Batch& batch) {
  for (const auto& line : batch.lines) {
    switch (line.level) {
      case LogLevel::kInfo:
        spdlog::info("{}", line.text);
        break;
      case LogLevel::kWarn:
        spdlog::warn("{}", line.text);
        break;
      case LogLevel::kError:
        spdlog::error("{}", line.text);
        break;
      case LogLevel::kCritical:
        spdlog::critical("{}", line.text);
        break;
    }
  }
  if (batch.dropped > 0) {
    spdlog::warn("log_lines_dropped count={} (more than {} in one step)", batch.dropped, kMaxLines);
  }
}

}  // namespace zeus::daemon
