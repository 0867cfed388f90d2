// The ecosystem's MCAP reader and ROS 2 CDR decoder for the recording tests: npm packages
// installed once under the build tree (node from Debian), and check_mcap.mjs run over files.
#pragma once

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace zeus::testing {

// node_modules holding @mcap/core, @foxglove/rosmsg, @foxglove/rosmsg2-serialization and the
// zstd and lz4 decompressors; empty with the reason in `why` when node or the registry is missing.
inline std::filesystem::path mcap_node_modules(std::string& why) {
  const std::filesystem::path root = std::filesystem::path(ZEUS_BINARY_DIR) / "node_mcap";
  const auto modules = root / "node_modules";
  const auto installed = [&] {
    return std::filesystem::exists(modules / "@foxglove/rosmsg2-serialization/package.json") &&
           std::filesystem::exists(modules / "@foxglove/wasm-lz4/package.json");
  };
  if (installed()) return modules;
  if (std::system("command -v node >/dev/null && command -v npm >/dev/null") != 0) {
    why = "node and npm are not installed";
    return {};
  }
  // Tests running side by side install once: the others wait on the lock, then find it done.
  std::filesystem::create_directories(root);
  const int lock = ::open((root / "install.lock").c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
  if (lock < 0 || ::flock(lock, LOCK_EX) != 0) {
    why = "cannot lock " + (root / "install.lock").string();
    if (lock >= 0) ::close(lock);
    return {};
  }
  int status = 0;
  if (!installed()) {
    const std::string command =
        "npm install --prefix '" + root.string() +
        "' --no-audit --no-fund --loglevel=error @mcap/core@2.2.2 @foxglove/rosmsg@5.0.5 "
        "@foxglove/rosmsg2-serialization@3.1.0 @foxglove/wasm-zstd@1.0.1 @foxglove/wasm-lz4@1.0.2 "
        "> '" +
        (root / "npm.log").string() + "' 2>&1";
    status = std::system(command.c_str());
  }
  ::close(lock);  // releases the lock
  if (status != 0) {
    why = "npm install failed: see " + (root / "npm.log").string();
    return {};
  }
  return modules;
}

// Runs tests/mcap/check_mcap.mjs over `files`; its exit status, its output in `report` (the
// summary JSON, or what failed).
inline int check_mcap(const std::filesystem::path& modules,
                      const std::vector<std::filesystem::path>& files,
                      const std::filesystem::path& out, std::string& report) {
  std::string command = "node '" + std::string(ZEUS_SOURCE_DIR) + "/tests/mcap/check_mcap.mjs' '" +
                        modules.string() + "'";
  for (const auto& file : files) command += " '" + file.string() + "'";
  command += " > '" + out.string() + "' 2>&1";
  const int rc = std::system(command.c_str());
  std::ifstream in(out);
  report.assign(std::istreambuf_iterator<char>(in), {});
  return rc;
}

}  // namespace zeus::testing
