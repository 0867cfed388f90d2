// zeus-can: candump/cansend/canplayer for any zeus bus URI, so vbus benches need no can-utils.
//   zeus-can dump URI [--count N] [--timeout S] [--filter ID[:MASK]|ID~MASK]... [--plain]
//   [--errors] zeus-can send URI FRAME...          FRAME as cansend: 123#DEADBEEF, 1F334455#,
//   123##1AABB, 123#R zeus-can record URI FILE [--count N] [--duration S] [--filter ...] [--errors]
//   zeus-can replay URI FILE [--speed X]
#include <fmt/format.h>
#include <signal.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <regex>
#include <thread>

#include "zeus/can/bus_log.hpp"
#include "zeus/can/open_bus.hpp"
#include "zeus/dbc/candump.hpp"
#include "zeus/hal/config_error.hpp"

namespace {

using namespace zeus::can;

std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop = true;
}

void install_signal_handlers() {
  struct sigaction action {};
  action.sa_handler = on_signal;  // no SA_RESTART: blocking waits return promptly
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

std::uint32_t parse_hex(std::string_view text, std::string_view what, std::string_view whole) {
  std::uint32_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value, 16);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size()) {
    throw CLI::ValidationError("--filter",
                               fmt::format("'{}': {} '{}' is not hexadecimal", whole, what, text));
  }
  return value;
}

// candump's filter syntax: ID:MASK matches, ID~MASK inverts; 8 hex digits or an id above 0x7FF
// mean a 29-bit filter.
CanFilter parse_filter(const std::string& text) {
  const auto sep = text.find_first_of(":~");
  const std::string_view id_text = std::string_view(text).substr(0, sep);
  const std::uint32_t id = parse_hex(id_text, "id", text);
  const bool extended = id_text.size() == 8 || id > CanFrame::kMaxStandardId;
  std::optional<std::uint32_t> mask;
  if (sep != std::string::npos)
    mask = parse_hex(std::string_view(text).substr(sep + 1), "mask", text);
  CanFilter filter = extended ? CanFilter::extended(id, mask.value_or(CanFrame::kMaxExtendedId))
                              : CanFilter::standard(id, mask.value_or(CanFrame::kMaxStandardId));
  filter.invert = sep != std::string::npos && text[sep] == '~';
  return filter;
}

// cansend's frame syntax, parsed by zeus_dbc's candump reader (one grammar in the project).
CanFrame parse_frame(const std::string& text) {
  const std::string prefix = "(0.000000) zeus-can ";
  auto parsed = zeus::dbc::parse_candump_line(prefix + text);
  if (!parsed.ok()) {
    // Columns in the message count from the start of the synthetic line: make them the user's.
    std::string message = parsed.error_message();
    static const std::regex column(R"(col (\d+))");
    std::smatch m;
    if (std::regex_search(message, m, column)) {
      const long user_col = std::stol(m[1].str()) - static_cast<long>(prefix.size());
      message.replace(static_cast<std::size_t>(m.position(0)),
                      static_cast<std::size_t>(m.length(0)), fmt::format("col {}", user_col));
    }
    throw CLI::ValidationError(
        "FRAME", fmt::format("'{}' is not a frame like 123#DEADBEEF: {}", text, message));
  }
  CanFrame frame = parsed.value().frame;
  frame.stamp_ns = 0;
  return frame;
}

std::unique_ptr<CanBus> open_for_receive(const std::string& uri,
                                         const std::vector<std::string>& filters, bool errors) {
  BusOptions options;
  options.deliver_error_frames = errors;
  auto bus = open_bus(uri, options);
  if (!filters.empty()) {
    std::vector<CanFilter> parsed;
    for (const auto& f : filters) parsed.push_back(parse_filter(f));
    bus->set_filters(parsed);
  }
  return bus;
}

int cmd_dump(const std::string& uri, const std::vector<std::string>& filters, bool errors,
             bool plain, std::uint64_t count, double timeout_s) {
  auto bus = open_for_receive(uri, filters, errors);
  zeus::dbc::CandumpWriter writer(
      std::cout, plain ? zeus::dbc::CandumpFormat::kAbsolute : zeus::dbc::CandumpFormat::kLog);
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration<double>(timeout_s > 0 ? timeout_s : 1e9);
  std::uint64_t seen = 0;
  while (!g_stop && (count == 0 || seen < count) && std::chrono::steady_clock::now() < deadline) {
    if (auto frame = bus->receive(std::chrono::milliseconds(100))) {
      writer.write(*frame, bus->name());
      std::cout.flush();
      ++seen;
    }
  }
  return (count > 0 && seen < count) ? 1 : 0;
}

int cmd_send(const std::string& uri, const std::vector<std::string>& frames) {
  std::vector<CanFrame> parsed;
  for (const auto& f : frames) parsed.push_back(parse_frame(f));
  auto bus = open_bus(uri);
  int status = 0;
  for (std::size_t i = 0; i < parsed.size(); ++i) {
    const SendResult result = bus->send(parsed[i]);
    if (result != SendResult::kSent && result != SendResult::kQueued) {
      std::cerr << fmt::format("zeus-can: {}: {} ({})\n", frames[i], to_string(result),
                               bus->last_error());
      status = 1;
    }
  }
  // Give a full kernel queue a moment to drain so queued frames are not lost at exit.
  for (int i = 0; i < 100 && bus->flush_tx() > 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (bus->tx_queue_depth() > 0) status = 1;
  return status;
}

int cmd_record(const std::string& uri, const std::string& file,
               const std::vector<std::string>& filters, bool errors, std::uint64_t count,
               double duration_s) {
  auto bus = open_for_receive(uri, filters, errors);
  std::ofstream out(file, std::ios::out | std::ios::trunc);
  if (!out) throw zeus::hal::ConfigError(fmt::format("cannot write {}", file));
  RecordOptions options;
  if (count > 0) options.max_frames = count;
  if (duration_s > 0) {
    options.duration = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(duration_s));
  }
  const RecordStats stats = record(*bus, out, options, [] { return g_stop.load(); });
  if (!out) throw zeus::hal::ConfigError(fmt::format("writing {} failed", file));
  std::cerr << fmt::format("zeus-can: recorded {} frames ({} error frames) from {} to {}\n",
                           stats.frames, stats.error_frames, uri, file);
  return 0;
}

int cmd_replay(const std::string& uri, const std::string& file, double speed) {
  std::ifstream in(file);
  if (!in) throw zeus::hal::ConfigError(fmt::format("cannot read {}", file));
  auto bus = open_bus(uri);
  ReplayOptions options;
  options.speed = speed;
  options.source_name = file;
  options.on_bad_line = [](const std::string& message) {
    std::cerr << "zeus-can: " << message << "\n";
  };
  const ReplayStats stats = replay(*bus, in, options, [] { return g_stop.load(); });
  for (int i = 0; i < 100 && bus->flush_tx() > 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::cerr << fmt::format(
      "zeus-can: replayed {} frames onto {} ({} queued, {} dropped, {} invalid, {} bad lines, "
      "worst lateness {:.3f} ms)\n",
      stats.sent, uri, stats.queued, stats.dropped, stats.invalid, stats.bad_lines,
      static_cast<double>(stats.max_late_ns) / 1e6);
  return (stats.bad_lines + stats.invalid + stats.dropped) > 0 ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "zeus-can: dump, send, record and replay CAN frames on socketcan:<if> or vbus:<name>"};
  app.require_subcommand(1);
  std::string uri;
  std::string file;
  std::vector<std::string> filters;
  std::vector<std::string> frames;
  bool errors = false;
  bool plain = false;
  std::uint64_t count = 0;
  double seconds = 0;
  double speed = 1.0;
  const auto add_uri = [&](CLI::App* sub) {
    sub->add_option("uri", uri, "bus: socketcan:<interface> or vbus:<name>")->required();
  };
  const auto add_rx = [&](CLI::App* sub) {
    sub->add_option("--filter,-f", filters, "ID[:MASK] or ID~MASK in hex (candump syntax)");
    sub->add_flag("--errors,-e", errors, "include error frames");
    sub->add_option("--count,-n", count, "stop after N frames");
  };

  auto* dump = app.add_subcommand("dump", "print frames as candump -L lines (Ctrl-C ends)");
  add_uri(dump);
  add_rx(dump);
  dump->add_flag("--plain", plain, "candump -ta style instead of -L");
  dump->add_option("--timeout,-t", seconds, "give up after S seconds (exit 1 if --count not met)")
      ->check(CLI::NonNegativeNumber);

  auto* send = app.add_subcommand("send", "send frames given as ID#HEX (cansend syntax)");
  add_uri(send);
  send->add_option("frames", frames, "123#DEADBEEF, 12345678#00, 123##1AABB (FD), 123#R")
      ->required();

  auto* rec = app.add_subcommand("record", "record a bus to a candump -L log (Ctrl-C ends)");
  add_uri(rec);
  rec->add_option("file", file, "log to write")->required();
  add_rx(rec);
  rec->add_option("--duration,-d", seconds, "stop after S seconds")->check(CLI::NonNegativeNumber);

  auto* play = app.add_subcommand("replay", "replay a candump log at its original timing");
  add_uri(play);
  play->add_option("file", file, "candump log (-L, -ta, -tz or -tA stamps)")
      ->required()
      ->check(CLI::ExistingFile);
  play->add_option("--speed,-s", speed, "time scale: 2 = twice as fast, 0 = no waiting")
      ->check(CLI::NonNegativeNumber);

  CLI11_PARSE(app, argc, argv);
  install_signal_handlers();
  try {
    if (dump->parsed()) return cmd_dump(uri, filters, errors, plain, count, seconds);
    if (send->parsed()) return cmd_send(uri, frames);
    if (rec->parsed()) return cmd_record(uri, file, filters, errors, count, seconds);
    if (play->parsed()) return cmd_replay(uri, file, speed);
  } catch (const CLI::Error& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "zeus-can: " << e.what() << "\n";
    return 2;
  }
  return 2;
}
