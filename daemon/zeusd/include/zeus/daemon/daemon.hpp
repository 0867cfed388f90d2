// zeusd as a library object: constructed from a validated config (everything that can fail at
// start-up fails in the constructor, with a message naming file and field), then run() until a
// termination signal. One thread runs the 100 Hz control loop (step timer, signals and the CAN
// bus on one epoll set); drivers run on worker threads; the DDS link has Cyclone's own threads
// and queues what it accepted. When the profile sends on command, a fresh command is stepped at
// once on the Cyclone thread it arrived on (StepScheduler decides when; one mutex keeps steps
// one at a time), else at the loop's next period.
#pragma once

#include <memory>
#include <stdexcept>

#include "zeus/daemon/config.hpp"
#include "zeus/hal/config_error.hpp"

namespace zeus::daemon {

// Start-up failed (bad profile, DBC, bus URI, ...). what() is the user-facing sentence.
class StartupError : public hal::ConfigError {
 public:
  using hal::ConfigError::ConfigError;
};

struct RunOptions {
  std::filesystem::path record_path;  // overrides config.recording.path when non-empty
  // Also records the domain's rt/ topics and the bus into MCAP files in this directory.
  std::filesystem::path record_mcap_dir;
};

class Daemon {
 public:
  Daemon(DaemonConfig config, RunOptions options = {});
  ~Daemon();
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  // Runs until SIGTERM/SIGINT (after a safe stop when engaged). Returns the process exit code.
  int run();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace zeus::daemon
