#include "zeus/daemon/systemd_notifier.hpp"

#include <systemd/sd-daemon.h>

#include <cstdlib>

namespace zeus::daemon {

SystemdNotifier::SystemdNotifier() {
  under_systemd_ = std::getenv("NOTIFY_SOCKET") != nullptr;
  std::uint64_t usec = 0;
  // unset_environment=0: children (none today) may still see it; pid check is done by libsystemd.
  if (sd_watchdog_enabled(0, &usec) > 0) {
    watchdog_interval_ns_ = static_cast<std::int64_t>(usec) * 1000;
  }
}

void SystemdNotifier::send(const std::string& message) {
  if (under_systemd_) sd_notify(0, message.c_str());
}

void SystemdNotifier::ready(const std::string& status) {
  send("READY=1\nSTATUS=" + status);
}

void SystemdNotifier::status(const std::string& status) {
  send("STATUS=" + status);
}

void SystemdNotifier::stopping(const std::string& status) {
  send("STOPPING=1\nSTATUS=" + status);
}

bool SystemdNotifier::pet_watchdog(std::int64_t now_ns) {
  if (watchdog_interval_ns_ <= 0) return false;
  // Half the interval, as sd_watchdog_enabled(3) recommends, so one late tick never trips it.
  if (last_pet_ns_ != 0 && now_ns - last_pet_ns_ < watchdog_interval_ns_ / 2) return false;
  send("WATCHDOG=1");
  last_pet_ns_ = now_ns;
  return true;
}

}  // namespace zeus::daemon
