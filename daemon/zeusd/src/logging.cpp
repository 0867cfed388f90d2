#include "zeus/daemon/logging.hpp"

#include <pthread.h>
#include <signal.h>
#include <spdlog/async.h>
#include <spdlog/pattern_formatter.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace zeus::daemon {

namespace {

std::atomic<pid_t> log_writer_tid{0};

// %J: the message as a JSON string literal (quotes and escapes included).
class JsonMessageFlag : public spdlog::custom_flag_formatter {
 public:
  void format(const spdlog::details::log_msg& msg, const std::tm&,
              spdlog::memory_buf_t& dest) override {
    const std::string quoted =
        nlohmann::json(std::string(msg.payload.data(), msg.payload.size())).dump();
    dest.append(quoted.data(), quoted.data() + quoted.size());
  }
  std::unique_ptr<custom_flag_formatter> clone() const override {
    return std::make_unique<JsonMessageFlag>();
  }
};

}  // namespace

pid_t log_writer_thread_id() {
  return log_writer_tid.load();
}

void setup_logging(const std::string& level, const std::string& format) {
  const auto parsed = spdlog::level::from_str(level);
  if (parsed == spdlog::level::off && level != "off") {
    throw std::invalid_argument("unknown log level '" + level + "'");
  }
  // stderr, unbuffered lines: under systemd it goes to the journal, on a bench to the terminal.
  // Written by spdlog's own thread from a bounded queue: a slow or blocked stderr (a full pipe,
  // a stalled journal) costs the oldest queued lines, never a wait in the control loop.
  if (!spdlog::thread_pool()) {
    // The writer thread must never take a signal: zeusd handles SIGTERM/SIGINT on its signalfd
    // (a safe stop first), and a process-directed signal goes to any thread that has it
    // unblocked, whose default action would end zeusd at once. Threads inherit the creator's
    // mask: create it with every signal blocked, then restore ours.
    sigset_t all, previous;
    sigfillset(&all);
    pthread_sigmask(SIG_BLOCK, &all, &previous);
    spdlog::init_thread_pool(kLogQueueLines, 1, [] {
      ::pthread_setname_np(::pthread_self(), "zeusd-log");
      log_writer_tid = static_cast<pid_t>(::syscall(SYS_gettid));
    });
    pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  }
  auto logger = std::make_shared<spdlog::async_logger>(
      "zeusd", std::make_shared<spdlog::sinks::stderr_sink_mt>(), spdlog::thread_pool(),
      spdlog::async_overflow_policy::overrun_oldest);
  // UTC stamps: logs from the car and the bench line up with candump's epoch stamps.
  auto formatter = std::make_unique<spdlog::pattern_formatter>(spdlog::pattern_time_type::utc);
  if (format == "json") {
    formatter->add_flag<JsonMessageFlag>('J').set_pattern(
        R"({"ts":"%Y-%m-%dT%H:%M:%S.%fZ","level":"%l","logger":"%n","msg":%J})");
  } else if (format == "text") {
    formatter->set_pattern("%Y-%m-%dT%H:%M:%S.%fZ %^%-5l%$ %v");
  } else {
    throw std::invalid_argument("unknown log format '" + format + "'");
  }
  logger->set_formatter(std::move(formatter));
  logger->set_level(parsed);
  logger->flush_on(spdlog::level::trace);
  spdlog::set_default_logger(std::move(logger));
}

void flush_logging() {
  spdlog::shutdown();  // drains the queue, joins the writer thread
}

}  // namespace zeus::daemon
