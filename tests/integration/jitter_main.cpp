// zeus-itest-jitter: the machine's own jitter beside a long run (the soak), one SCHED_FIFO
// thread pinned per CPU (support/jitter_probe.hpp). Runs until SIGTERM or SIGINT, then prints
// the figures and every wake-up at least --threshold-ms late, one line each:
//   stall cpu=1 late_ms=100.4 at_ns=1798090135745324000
// so a harness can tell a stall of the machine from one of the process it measures.
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>

#include "support/jitter_probe.hpp"

int main(int argc, char** argv) {
  CLI::App app{"per-CPU SCHED_FIFO wake-up lateness until SIGTERM"};
  int priority = 20;
  double threshold_ms = 15.0;
  app.add_option("--priority", priority, "SCHED_FIFO priority of the probe threads (20)")
      ->check(CLI::Range(1, 99));
  app.add_option("--threshold-ms", threshold_ms, "list every wake-up this late (15)")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  // Blocked before the probe threads start, so they inherit the mask and sigwait gets them.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  zeus::itest::JitterProbe probe(priority);
  probe.record_stalls_from(static_cast<std::int64_t>(threshold_ms * 1000));
  int signal = 0;
  sigwait(&stop_signals, &signal);
  const auto figures = probe.stop();
  std::printf("%s%s\n", zeus::itest::JitterProbe::describe(figures).c_str(),
              probe.realtime() ? "" : " (SCHED_FIFO not permitted: normal scheduling)");
  for (const auto& s : probe.stalls())
    std::printf("stall cpu=%d late_ms=%.1f at_ns=%lld\n", s.cpu,
                static_cast<double>(s.late_us) / 1e3, static_cast<long long>(s.at_ns));
  return 0;
}
