#include "zeus/daemon/process_threads.hpp"

#include <filesystem>
#include <fstream>
#include <system_error>
#include <thread>

namespace zeus::daemon {

std::set<pid_t> process_thread_ids() {
  std::set<pid_t> ids;
  std::error_code ec;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task", ec)) {
    ids.insert(static_cast<pid_t>(std::stol(task.path().filename().string())));
  }
  return ids;
}

std::string thread_name(pid_t tid) {
  std::string name;
  std::ifstream comm("/proc/self/task/" + std::to_string(tid) + "/comm");
  std::getline(comm, name);
  return name;
}

bool wait_until_named(const std::set<pid_t>& threads, const std::string& creator_name,
                      std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    bool all_named = true;
    for (const pid_t tid : threads) all_named = all_named && thread_name(tid) != creator_name;
    if (all_named) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

}  // namespace zeus::daemon
