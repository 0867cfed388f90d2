// systemd Type=notify integration (libsystemd sd_notify). Outside systemd (no NOTIFY_SOCKET)
// every call is a cheap no-op, so the same binary runs on a bench and under a unit.
#pragma once

#include <cstdint>
#include <string>

namespace zeus::daemon {

class SystemdNotifier {
 public:
  SystemdNotifier();
  // WATCHDOG_USEC from the unit (0 when the watchdog is off); pet at half this interval.
  std::int64_t watchdog_interval_ns() const { return watchdog_interval_ns_; }

  void ready(const std::string& status);
  void status(const std::string& status);
  void stopping(const std::string& status);
  // Pets the watchdog if the interval since the last pet calls for it; returns true if sent.
  bool pet_watchdog(std::int64_t now_ns);

 private:
  void send(const std::string& message);
  bool under_systemd_ = false;
  std::int64_t watchdog_interval_ns_ = 0;
  std::int64_t last_pet_ns_ = 0;
};

}  // namespace zeus::daemon
