#include "zeus/daemon/bus_recorder.hpp"

#include <fmt/format.h>
#include <time.h>

#include <cerrno>
#include <cstring>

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
  writer_ = std::make_unique<FileWriterThread>(path);  // throws hal::ConfigError naming path
  path_ = path;
  frames_ = 0;
  failed_ = false;
  pending_.clear();
}

void BusRecorder::stop() {
  if (!writer_) return;
  if (!failed_) writer_->submit(pending_);
  pending_.clear();
  writer_->drain();
  writer_.reset();  // writes what is queued, closes the file
}

void BusRecorder::write(const dbc::CanFrame& frame, FrameOrigin origin) {
  if (mcap_) mcap_->record_can_frame(interface_, frame, origin == FrameOrigin::kSent);
  if (!active()) return;
  pending_ += dbc::format_candump({frame, interface_, true}, dbc::CandumpFormat::kLog);
  pending_ += origin == FrameOrigin::kSent ? " T\n" : " R\n";
  ++frames_;
}

std::optional<std::string> BusRecorder::flush() {
  if (!active()) return std::nullopt;
  if (writer_->submit(pending_)) return std::nullopt;
  failed_ = true;
  pending_.clear();
  return fmt::format("{}: write failed after {} frames: {}", path_.string(), frames_,
                     writer_->error().value_or("stream error"));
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
