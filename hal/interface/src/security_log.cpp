#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <deque>
#include <mutex>

#include "zeus/interface/security.hpp"

namespace zeus::interface {

namespace {

constexpr std::size_t kMaxRefusals = 32;

struct RefusalLog {
  std::mutex mutex;
  std::deque<std::string> refusals;
};

RefusalLog& refusal_log() {
  static RefusalLog log;
  return log;
}

void on_cyclone_log(void*, const dds_log_data_t* data) {
  std::fwrite(data->message, 1, data->size, stderr);
  const std::size_t skip = std::min(data->hdrsize, data->size);
  std::string sentence =
      translate_security_log(std::string_view(data->message + skip, data->size - skip));
  if (sentence.empty()) return;
  RefusalLog& log = refusal_log();
  std::lock_guard lock(log.mutex);
  if (std::find(log.refusals.begin(), log.refusals.end(), sentence) != log.refusals.end()) return;
  if (log.refusals.size() >= kMaxRefusals) log.refusals.pop_front();
  log.refusals.push_back(std::move(sentence));
}

}  // namespace

std::string translate_security_log(std::string_view line) {
  return std::string(line);
}

void install_security_log() {
  static std::once_flag once;
  std::call_once(once, [] { dds_set_log_sink(&on_cyclone_log, nullptr); });
}

std::vector<std::string> security_refusals() {
  RefusalLog& log = refusal_log();
  std::lock_guard lock(log.mutex);
  return {log.refusals.begin(), log.refusals.end()};
}

}  // namespace zeus::interface
