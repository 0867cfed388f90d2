// zeusctl: drive-by-wire by hand. A client like any other: everything goes through zeusd's
// command authority and safety core, and a refusal prints zeusd's reason and exits non-zero.
//
// Actions chain in one process (one DDS participant, so one commander), steps may repeat:
//   zeusctl arm engage gear D steer 5 accel 0.5 hold --for 3 steer 0 hold --for 2 estop
// or run `zeusctl shell` and type them, one or more per line. Once armed, the session sends
// its manual command at 50 Hz (zeusd's command timeout is 100 ms), so the car keeps the last
// command between steps and while the shell waits for the next line.
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "actions.hpp"
#include "keys_command.hpp"
#include "session.hpp"
#include "zeus/interface/dds_config.hpp"
#include "zeus/interface/local_stop.hpp"
#include "zeus/interface/names.hpp"

namespace {

using namespace zeus::zeusctl;
namespace itf = zeus::interface;

void on_signal(int) {
  g_interrupted = true;
}

// No SA_RESTART: a Ctrl-C also ends the shell's blocking read of the next line.
void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

struct Options {
  std::string name = "zeusctl";
  int domain = -1;
  std::string iface, peer;
  int timeout_ms = 2000;
  int lease_ms = 100;
  std::string socket;      // zeusd's local socket ("" = the default for the domain)
  std::string supervisor;  // zeusd's participant GUID ("" = ask the socket, else first seen)
  std::string identity;    // DDS Security identity directory ("" = unsecured)
};

std::uint32_t domain_of(const Options& o) {
  return o.domain >= 0 ? static_cast<std::uint32_t>(o.domain) : itf::domain_from_env();
}

std::string socket_of(const Options& o) {
  return o.socket.empty() ? itf::default_stop_socket(domain_of(o)).string() : o.socket;
}

zeus::client::ClientConfig make_config(const Options& o) {
  zeus::client::ClientConfig c;
  c.name = o.name;
  c.dds.domain_id = domain_of(o);
  if (!o.iface.empty()) c.dds.config_xml = itf::two_host_config_xml(o.iface, {o.peer});
  c.reply_timeout = std::chrono::milliseconds(o.timeout_ms);
  c.timing.liveliness_lease_ns = static_cast<std::int64_t>(o.lease_ms) * 1'000'000;
  c.heartbeat_period = std::chrono::milliseconds(std::max(5, o.lease_ms / 5));
  c.supervisor_id = o.supervisor;
  c.supervisor_socket = socket_of(o);
  if (!o.identity.empty()) c.dds.identity = o.identity;  // else ZEUS_IDENTITY, if set
  return c;
}

// estop/disengage/reset --local: zeusd's local socket, no DDS participant at all.
int run_local(const Action& a, const Options& o) {
  const std::string socket = a.socket.empty() ? socket_of(o) : a.socket;
  const auto verb = itf::local_verb(a.verb == Verb::kEstop       ? "estop"
                                    : a.verb == Verb::kDisengage ? "disengage"
                                                                 : "reset");
  const auto reply = itf::local_request(socket, *verb, std::chrono::milliseconds(o.timeout_ms));
  const char* what = itf::to_string(*verb);
  if (!reply.answered) {
    std::cerr << "zeusctl: " << what << " --local: " << reply.error << "\n";
    return kNoDaemon;
  }
  if (!reply.accepted) {
    std::cout << what << ": refused: " << reply.reason << " (state " << reply.mode << ")\n";
    return kRefused;
  }
  std::cout << what << ": accepted (state " << reply.mode << ")\n";
  return kOk;
}

// The DDS session, made when the first action needs it: a chain of local stops never joins
// the domain (it may be unreachable, or its participant indices taken).
class LazySession {
 public:
  explicit LazySession(const Options& o) : options_(o) {}
  Session& get() {
    if (!session_) session_ = std::make_unique<Session>(make_config(options_));
    return *session_;
  }
  int run(const Action& a) { return a.local ? run_local(a, options_) : get().run(a); }
  int finish() { return session_ ? session_->finish() : kOk; }

 private:
  const Options& options_;
  std::unique_ptr<Session> session_;
};

// Ctrl-C ends the session; ending a `watch` that way is its normal end.
int run_chain(LazySession& session, const std::vector<Action>& actions) {
  for (const Action& a : actions) {
    const int rc = session.run(a);
    if (g_interrupted) return a.verb == Verb::kWatch ? kOk : kInterrupted;
    if (rc != kOk) return rc;
  }
  return kOk;
}

int run_shell(LazySession& session) {
  const bool tty = isatty(STDIN_FILENO);
  std::string line;
  int last = kOk;
  while (!g_interrupted) {
    if (tty) std::cout << "zeusctl> " << std::flush;
    if (!std::getline(std::cin, line)) break;
    const auto chain = parse_actions(split_words(line), true);
    if (!chain.error.empty()) {
      if (chain.error != "no action given") {
        std::cout << "zeusctl: " << chain.error << "\n";
        last = kUsage;
      }
      continue;
    }
    if (chain.actions.front().verb == Verb::kQuit) break;
    if (chain.actions.front().verb == Verb::kHelp) {
      std::cout << actions_help();
      continue;
    }
    last = run_chain(session, chain.actions);  // a refusal is printed; the shell goes on
  }
  if (g_interrupted && tty) std::cout << "\n";  // off the prompt line
  return g_interrupted ? kInterrupted : last;
}

int run(int argc, char** argv) {
  install_signal_handlers();
  std::cout << std::unitbuf;  // each line out at once, also into pipes (scripts, tmux logs)
  CLI::App app{"zeusctl: drive a zeus car by hand (all through zeusd's safety core)", "zeusctl"};
  app.footer(std::string(actions_help()) +
             "\nExample:  zeusctl arm engage gear D steer 5 accel 0.5 hold --for 3 estop\n"
             "Exit status: 0 ok, 1 refused (the reason is printed), 2 zeusd not reachable,\n"
             "3 usage, 130 interrupted.");
  Options o;
  app.add_option("--name", o.name, "commander name shown in status");
  app.add_option("--domain", o.domain, "DDS domain id (default: ZEUS_DDS_DOMAIN or 0)")
      ->check(CLI::Range(0, 230));
  app.add_option("--iface", o.iface, "two-host mode: network interface (default: loopback)");
  app.add_option("--peer", o.peer, "two-host mode: zeusd host address")->needs("--iface");
  app.add_option("--timeout-ms", o.timeout_ms, "discovery and reply timeout")
      ->check(CLI::Range(50, 60000));
  app.add_option("--lease-ms", o.lease_ms,
                 "liveliness lease: zeusd drops our command lease this long after we vanish")
      ->check(CLI::Range(20, 1000));
  app.add_option(
      "--socket", o.socket,
      "zeusd's local socket: for --local stops, and to learn zeusd's participant "
      "(default: $XDG_RUNTIME_DIR/zeus/zeusd-DOMAIN.sock or /run/zeus/zeusd-DOMAIN.sock)");
  app.add_option("--supervisor", o.supervisor,
                 "zeusd's participant GUID: take replies and status only from it (default: as "
                 "the socket names it, else the first zeusd status seen)");
  app.add_option("--identity", o.identity,
                 "DDS Security identity directory (`zeusctl keys issue`; default: ZEUS_IDENTITY); "
                 "needed on a secured car, whose zeusd neither sees nor hears an unsecured "
                 "zeusctl");
  app.prefix_command();  // the first action word ends the options; the rest is the chain
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kOk : kUsage;
  }
  const auto chain = parse_actions(app.remaining(), false);
  if (!chain.error.empty()) {
    std::cerr << "zeusctl: " << chain.error << " (zeusctl --help lists the actions)\n";
    return kUsage;
  }
  try {
    LazySession session(o);
    const int rc = chain.actions.front().verb == Verb::kShell ? run_shell(session)
                                                              : run_chain(session, chain.actions);
    const int left = session.finish();
    return rc != kOk ? rc : left;
  } catch (const std::exception& e) {
    std::cerr << "zeusctl: " << e.what() << "\n";
    return kNoDaemon;
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc > 1 && std::string_view(argv[1]) == "keys") return run_keys(argc - 1, argv + 1);
    return run(argc, argv);
  } catch (const std::exception& e) {  // a bad option definition or environment, not the car
    std::cerr << "zeusctl: " << e.what() << "\n";
  } catch (...) {
    std::cerr << "zeusctl: unexpected error\n";
  }
  return kNoDaemon;
}
