// main() of every integration test binary: GoogleTest's, with the machine's own jitter measured
// in the same run. A probe thread pinned to each CPU at SCHED_FIFO 30 (above zeusd, the
// simulators and the clients) wakes every millisecond; a wake-up at least ZEUS_ITEST_STALL_MS
// (50) late means nothing in this machine ran on that CPU for that long — a hypervisor taking
// the virtual CPU away, seen here as exactly 100 ms while both CPUs are saturated. A test that
// fails while the machine stalled is run once more and both outcomes are printed; a failure
// without such a stall, or a second failure, fails. Real processes with 50-100 ms deadlines
// (command age, command silence, feedback lag) cannot pass through a stall of the machine they
// run on, and the safety core's reaction to one (FAULT, safe stop) is the right one.
#include <gtest/gtest.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "support/jitter_probe.hpp"

namespace {

constexpr int kProbePriority = 30;

std::int64_t stall_threshold_us() {
  const char* text = std::getenv("ZEUS_ITEST_STALL_MS");
  if (text == nullptr || *text == '\0') return 50'000;
  char* end = nullptr;
  const double ms = std::strtod(text, &end);
  if (end == text || *end != '\0' || !(ms > 0)) {
    std::fprintf(stderr, "ZEUS_ITEST_STALL_MS='%s' is not a positive number of ms\n", text);
    std::exit(2);
  }
  return static_cast<std::int64_t>(ms * 1000);
}

int run_tests(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

// One attempt in a child process, so a second attempt starts clean (its own pid, hence its own
// bus names, sockets and DDS domain locks). The child dies with this process.
int attempt(int argc, char** argv) {
  std::fflush(nullptr);
  const pid_t parent = ::getpid();
  const pid_t child = ::fork();
  if (child < 0) {
    std::perror("fork");
    return 2;
  }
  if (child == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(2);
    const int status = run_tests(argc, argv);
    std::fflush(nullptr);
    ::_exit(status);
  }
  int status = 0;
  while (::waitpid(child, &status, 0) < 0) {
    if (errno != EINTR) return 2;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  std::printf("[machine] the test process died of signal %d (%s)\n", WTERMSIG(status),
              ::strsignal(WTERMSIG(status)));
  return 128 + WTERMSIG(status);
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    // Discovery (ctest's gtest_discover_tests) only lists the tests.
    if (std::strcmp(argv[i], "--gtest_list_tests") == 0) return run_tests(argc, argv);
  }
  const std::int64_t threshold_us = stall_threshold_us();
  int status = 0;
  for (int round = 1; round <= 2; ++round) {
    zeus::itest::JitterProbe probe(kProbePriority);
    probe.record_stalls_from(threshold_us);
    status = attempt(argc, argv);
    probe.stop();
    const auto stalls = probe.stalls();
    constexpr std::size_t kShown = 10;
    for (std::size_t k = 0; k < stalls.size() && k < kShown; ++k) {
      std::printf(
          "[machine] CPU %d stalled: a SCHED_FIFO %d probe pinned to it woke %.1f ms late\n",
          stalls[k].cpu, kProbePriority, static_cast<double>(stalls[k].late_us) / 1e3);
    }
    if (stalls.size() > kShown) std::printf("[machine] ... and %zu more\n", stalls.size() - kShown);
    if (!probe.realtime())
      std::printf("[machine] SCHED_FIFO not permitted: the stall probe ran at normal priority\n");
    // Only failed assertions are retried (exit status 1), never a crash.
    if (status != 1 || stalls.empty() || round == 2) break;
    std::printf(
        "[machine] the test failed while the machine stalled (%zu wake-up(s) >= %g ms "
        "late): running it once more\n",
        stalls.size(), static_cast<double>(threshold_us) / 1e3);
  }
  std::fflush(stdout);
  return status;
}
