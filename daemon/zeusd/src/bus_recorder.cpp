#include "zeus/daemon/bus_recorder.hpp"

#include <fmt/format.h>
#include <time.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "zeus/dbc/candump.hpp"
#include "zeus/hal/config_error.hpp"
#include "zeus/interface/recorder.hpp"

namespace zeus::daemon {

BusRecorder::BusRecorder(std::string interface_name) : interface_(std::move(interface_name)) {}

BusRecorder::~BusRecorder() {
  stop();
}

void BusRecorder::start(const std::filesystem::path& path) {
  stop();
  if (path.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(path.parent_path(), ec);
  }
  out_.open(path, std::ios::out | std::ios::trunc);
  if (!out_) {
    throw hal::ConfigError(fmt::format("{}: cannot open recording for writing: {}", path.string(),
                                       std::strerror(errno)));
  }
  path_ = path;
  frames_ = 0;
  failure_errno_ = 0;
}

void BusRecorder::stop() {
  if (!out_.is_open()) return;
  out_.flush();
  out_.close();
}

void BusRecorder::write(const dbc::CanFrame& frame, FrameOrigin origin) {
  if (mcap_) mcap_->record_can_frame(interface_, frame, origin == FrameOrigin::kSent);
  if (!out_.is_open()) return;
  out_ << dbc::format_candump({frame, interface_, true}, dbc::CandumpFormat::kLog)
       << (origin == FrameOrigin::kSent ? " T\n" : " R\n");
  if (!out_ && failure_errno_ == 0) failure_errno_ = errno;  // the buffer's write failed
  ++frames_;
}

std::optional<std::string> BusRecorder::flush() {
  if (!out_.is_open()) return std::nullopt;
  if (out_) {
    errno = 0;
    out_.flush();
    if (out_) return std::nullopt;
    failure_errno_ = errno;
  }
  const int err = failure_errno_;
  failure_errno_ = 0;
  out_.close();
  return fmt::format("{}: write failed after {} frames: {}", path_.string(), frames_,
                     err != 0 ? std::strerror(err) : "stream error");
}

std::filesystem::path BusRecorder::timestamped_path(const std::filesystem::path& directory,
                                                    std::int64_t wall_ns) {
  const time_t seconds = static_cast<time_t>(wall_ns / 1'000'000'000);
  std::tm utc{};
  ::gmtime_r(&seconds, &utc);
  char name[64];
  std::strftime(name, sizeof name, "zeusd-%Y%m%dT%H%M%SZ.log", &utc);
  return directory.empty() ? std::filesystem::path(name) : directory / name;
}

}  // namespace zeus::daemon
