// Which shared objects zeusd's control path can reach, on a made-up dependency graph and on
// this test's own process; and the lock itself in a child process (where memory locking is
// permitted): the executable and libc faulted in and locked, a library only a "driver-only"
// library needs locked on first touch only.
#include "zeus/daemon/memory_lock.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cinttypes>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace zeus::daemon {
namespace {

LoadedObject object(std::string path, std::string soname, std::vector<std::string> needed) {
  return {std::move(path), std::move(soname), std::move(needed), {}};
}

std::set<std::string> names(const std::vector<LoadedObject>& objects,
                            const std::set<std::size_t>& indices) {
  std::set<std::string> out;
  for (const std::size_t i : indices) out.insert(objects[i].soname);
  return out;
}

TEST(MemoryLock, OnlyWhatTheDriverOnlyLibrariesAloneNeedIsOffThePath) {
  const std::vector<LoadedObject> objects{
      object("", "zeusd", {"libopencv_core.so", "libddsc.so", "libz.so", "libc.so"}),
      object("/l/libopencv_core.so", "libopencv_core.so", {"libgdal.so", "libz.so", "libc.so"}),
      object("/l/libgdal.so", "libgdal.so", {"libicu.so", "libc.so"}),
      object("/l/libicu.so", "libicu.so", {"libc.so"}),
      object("/l/libddsc.so", "libddsc.so", {"libc.so"}),
      object("/l/libz.so", "libz.so", {"libc.so"}),
      object("/l/libc.so", "libc.so", {}),
      // dlopen'd (nobody needs it): a root, and what it needs is on the path too.
      object("/l/libdds_security_crypto.so", "libdds_security_crypto.so", {"libcrypto.so"}),
      object("/l/libcrypto.so", "libcrypto.so", {"libc.so"}),
      object("linux-vdso.so.1", "linux-vdso.so.1", {}),
  };
  EXPECT_EQ(names(objects, off_the_control_path(objects, {"libopencv_"})),
            (std::set<std::string>{"libopencv_core.so", "libgdal.so", "libicu.so"}));
  EXPECT_TRUE(off_the_control_path(objects, {}).empty());
}

TEST(MemoryLock, ThisProcesssObjectsAndTheirDependencies) {
  const auto objects = loaded_objects();
  ASSERT_FALSE(objects.empty());
  EXPECT_TRUE(objects.front().path.empty());  // the executable first
  EXPECT_FALSE(objects.front().segments.empty());
  const auto libc = std::find_if(objects.begin(), objects.end(),
                                 [](const LoadedObject& o) { return o.soname == "libc.so.6"; });
  ASSERT_NE(libc, objects.end());
  const auto yaml = std::find_if(objects.begin(), objects.end(), [](const LoadedObject& o) {
    return o.soname.starts_with("libyaml-cpp.so");
  });
  ASSERT_NE(yaml, objects.end()) << "the daemon's core links yaml-cpp";
  EXPECT_NE(std::find(yaml->needed.begin(), yaml->needed.end(), "libc.so.6"), yaml->needed.end());
  // yaml-cpp as if it were driver-only: it is off the path, libc (which everyone needs) is not.
  const auto off = names(objects, off_the_control_path(objects, {"libyaml-cpp"}));
  EXPECT_TRUE(off.contains(yaml->soname));
  EXPECT_FALSE(off.contains("libc.so.6"));
  EXPECT_FALSE(off.contains(objects.front().soname));
}

bool memory_locking_permitted() {
  rlimit limit{};
  return ::geteuid() == 0 ||
         (::getrlimit(RLIMIT_MEMLOCK, &limit) == 0 && limit.rlim_cur == RLIM_INFINITY);
}

// Rss and Size (kB) of the mapping of `path_part` with permissions `perms`, from smaps.
std::pair<long, long> rss_and_size(const std::string& path_part, const std::string& perms) {
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool in = false;
  long size = -1, rss = -1;
  while (std::getline(smaps, line)) {
    if (line.find('-') < line.find(' ') && line.find(' ') != std::string::npos &&
        std::isxdigit(static_cast<unsigned char>(line[0]))) {
      if (in && size >= 0 && rss >= 0) return {rss, size};
      std::istringstream fields(line);
      std::string range, p, offset, dev, inode, name;
      fields >> range >> p >> offset >> dev >> inode >> name;
      in = p == perms && name.find(path_part) != std::string::npos;
      size = rss = -1;
    } else if (in) {
      std::sscanf(line.c_str(), "Size: %ld kB", &size);
      std::sscanf(line.c_str(), "Rss: %ld kB", &rss);
    }
  }
  if (in && size >= 0 && rss >= 0) return {rss, size};
  return {-1, -1};
}

TEST(MemoryLock, FaultsInTheControlPathAndLeavesDriverOnlyLibrariesToFirstTouch) {
  if (!memory_locking_permitted())
    GTEST_SKIP() << "memory locking is not permitted here (needs CAP_IPC_LOCK or an unlimited "
                    "RLIMIT_MEMLOCK)";
  // In a child: locking is for the life of the process.
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    int failures = 0;
    try {
      const MemoryLockReport report = lock_memory({"libyaml-cpp"});
      if (report.off_path_objects == 0 || report.on_fault_kib == 0 || report.populated_kib == 0)
        failures |= 1;
      const auto [libc_rss, libc_size] = rss_and_size("libc.so.6", "r-xp");
      if (libc_size <= 0 || libc_rss != libc_size) failures |= 2;  // faulted in whole
      const auto [yaml_rss, yaml_size] = rss_and_size("libyaml-cpp.so", "r-xp");
      if (yaml_size <= 0 || yaml_rss >= yaml_size) failures |= 4;  // only the pages touched
      std::ifstream status("/proc/self/status");
      std::string line;
      long locked = 0;
      while (std::getline(status, line)) std::sscanf(line.c_str(), "VmLck: %ld kB", &locked);
      if (locked <= 0) failures |= 8;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "lock_memory: %s\n", e.what());
      failures |= 16;
    }
    ::_exit(failures);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0)
      << "1: nothing off the path or on fault; 2: libc's text not all resident; 4: yaml-cpp's "
         "text all resident; 8: nothing locked; 16: lock_memory threw";
}

}  // namespace
}  // namespace zeus::daemon
