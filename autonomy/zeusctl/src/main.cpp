// zeusctl: drive-by-wire by hand. A client like any other: everything goes through zeusd's
// command authority and safety core, and a refusal prints why and exits non-zero.
//
// Actions chain in one process (one DDS participant, so one commander):
//   zeusctl arm engage gear D steer 5 accel 0.5 hold --for 3 estop
// or run `zeusctl shell` and type them one per line. A single command is sent once; the safety
// core's watchdog stops the car when commands stop, so `hold --for S` keeps it coming.
#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <iostream>
#include <thread>

#include "view.hpp"
#include "zeus/client/client.hpp"
#include "zeus/interface/names.hpp"
#include "zeus/interface/time.hpp"

namespace {

using namespace std::chrono_literals;
namespace itf = zeus::interface;

std::atomic<bool> g_interrupted{false};
void on_signal(int) {
  g_interrupted = true;
}

enum Exit : int { kOk = 0, kRefused = 1, kNoDaemon = 2, kUsage = 3 };

struct Options {
  std::string name = "zeusctl";
  int domain = -1;
  std::string iface, peer;
  int timeout_ms = 2000;
  int lease_ms = 100;
};

// Values the subcommands parse into.
struct Args {
  double steer_deg = 0, accel_mps2 = 0, brake_fraction = 0, hold_s = 1, watch_hz = 10;
  std::string gear;
  int watch_count = 0;
};

class Session {
 public:
  explicit Session(const Options& o) : client_(make_config(o)) {}

  static zeus::client::ClientConfig make_config(const Options& o) {
    zeus::client::ClientConfig c;
    c.name = o.name;
    if (o.domain >= 0) c.dds.domain_id = static_cast<std::uint32_t>(o.domain);
    if (!o.iface.empty()) c.dds.config_xml = itf::two_host_config_xml(o.iface, {o.peer});
    c.reply_timeout = std::chrono::milliseconds(o.timeout_ms);
    c.timing.liveliness_lease_ns = static_cast<std::int64_t>(o.lease_ms) * 1'000'000;
    c.heartbeat_period = std::chrono::milliseconds(std::max(5, o.lease_ms / 5));
    return c;
  }

  int connect(std::chrono::milliseconds timeout) {
    if (connected_) return kOk;
    if (!client_.wait_for_daemon(timeout)) {
      std::cerr << "zeusctl: zeusd not found on DDS domain " << client_.config().dds.domain_id
                << " within " << timeout.count() << " ms\n";
      return kNoDaemon;
    }
    connected_ = true;
    return kOk;
  }

  int request(itf::RequestKind kind) {
    if (int rc = connect(client_.config().reply_timeout); rc != kOk) return rc;
    const auto reply = client_.request(kind);
    if (reply.timed_out) {
      std::cerr << "zeusctl: " << itf::to_string(kind) << ": " << reply.reason << "\n";
      return kNoDaemon;
    }
    if (!reply) {
      std::cout << itf::to_string(kind) << ": refused: " << reply.reason << " (state "
                << reply.state << ")\n";
      return kRefused;
    }
    std::cout << itf::to_string(kind) << ": accepted (state " << reply.state << ")\n";
    return kOk;
  }

  // Sends the manual command once, then reports whether the daemon took it: the status
  // (20 Hz) shows either our rejection or the accepted count going up (only the lease holder's
  // commands are accepted, so an increase is ours).
  int send(const char* what) {
    if (int rc = connect(client_.config().reply_timeout); rc != kOk) return rc;
    const auto deadline = std::chrono::steady_clock::now() + client_.config().reply_timeout;
    while (!client_.status() && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(5ms);
    }
    if (!client_.status()) {
      std::cerr << "zeusctl: " << what << ": no status from zeusd\n";
      return kNoDaemon;
    }
    const auto before = rejections();
    const auto accepted_before = client_.status()->commands_accepted;
    client_.send(manual_);
    manual_.gear.reset();  // a gear change is asked once
    while (std::chrono::steady_clock::now() < deadline) {
      if (const auto why = my_rejection(before)) {
        std::cout << what << ": refused: " << *why << "\n";
        return kRefused;
      }
      if (client_.status()->commands_accepted > accepted_before) {
        std::cout << what << ": sent (steer "
                  << fmt::format("{:.1f}", manual_.steer_rad * 180 / M_PI) << " deg, accel "
                  << manual_.accel_mps2 << " m/s^2, brake " << manual_.brake_fraction << ")\n";
        return kOk;
      }
      std::this_thread::sleep_for(5ms);
    }
    std::cerr << "zeusctl: " << what << ": no confirmation from zeusd\n";
    return kNoDaemon;
  }

  int hold(double seconds) {
    if (int rc = connect(client_.config().reply_timeout); rc != kOk) return rc;
    std::cout << fmt::format("hold: sending the manual command at 50 Hz for {:.1f} s\n", seconds);
    const auto start = std::chrono::steady_clock::now();
    const auto before = rejections();
    while (!g_interrupted &&
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() <
               seconds) {
      client_.send(manual_);
      manual_.gear.reset();
      if (const auto why = my_rejection(before)) {
        std::cout << "hold: refused: " << *why << "\n";
        return kRefused;
      }
      std::this_thread::sleep_for(20ms);
    }
    g_interrupted = false;
    std::cout << "hold: done\n";
    return kOk;
  }

  int status() {
    connect(std::chrono::milliseconds(client_.config().reply_timeout));
    // Status and state are transient-local: a fresh reader gets the latest at once.
    const auto deadline = std::chrono::steady_clock::now() + client_.config().reply_timeout;
    while (std::chrono::steady_clock::now() < deadline &&
           !(client_.status() && client_.vehicle_state())) {
      std::this_thread::sleep_for(10ms);
    }
    std::cout << zeus::zeusctl::render_status(client_.status(), client_.vehicle_state(),
                                              itf::now_realtime_ns(), client_.id());
    return client_.status() ? kOk : kNoDaemon;
  }

  int watch(double hz, int count) {
    const bool tty = isatty(STDOUT_FILENO);
    for (int i = 0; !g_interrupted && (count == 0 || i < count); ++i) {
      const std::string view = zeus::zeusctl::render_status(
          client_.status(), client_.vehicle_state(), itf::now_realtime_ns(), client_.id());
      // Home + clear-to-end keeps the picture in place without flicker.
      std::cout << (tty ? "\033[H\033[J" : "\n") << view << std::flush;
      std::this_thread::sleep_for(std::chrono::duration<double>(1.0 / hz));
    }
    g_interrupted = false;
    return kOk;
  }

  zeus::client::Command& manual() { return manual_; }

 private:
  // Rejections the daemon counted since `before`, if the latest names this client (the
  // authority names the sender, "from <GUID>", in every rejection it reports).
  std::optional<std::string> my_rejection(std::uint64_t before) const {
    const auto s = client_.status();
    if (!s || total_rejections(*s) <= before) return std::nullopt;
    if (s->last_rejection.find("from " + client_.id()) == std::string::npos) {
      return std::nullopt;
    }
    return s->last_rejection;
  }
  std::uint64_t rejections() const {
    const auto s = client_.status();
    return s ? total_rejections(*s) : 0;
  }
  static std::uint64_t total_rejections(const zeus::client::Status& s) {
    return s.rejected_not_commander + s.rejected_stale + s.rejected_replayed + s.rejected_future +
           s.rejected_invalid;
  }

  zeus::client::Client client_;
  zeus::client::Command manual_;
  bool connected_ = false;
};

void add_actions(CLI::App& app, Args& a) {
  app.add_subcommand("status", "print supervisor status and vehicle state once");
  auto* watch = app.add_subcommand("watch", "live view: state, speed, steering, gear, sensors");
  watch->add_option("--rate", a.watch_hz, "refreshes per second")->check(CLI::Range(0.5, 50.0));
  watch->add_option("--count", a.watch_count, "stop after N refreshes (0 = until Ctrl-C)");
  for (const char* r : {"arm", "disarm", "engage", "disengage", "reset", "estop"}) {
    app.add_subcommand(r, std::string("request: ") + r);
  }
  app.add_subcommand("steer", "steering angle, road wheel, degrees (left positive)")
      ->add_option("DEG", a.steer_deg)
      ->required()
      ->check(CLI::Range(-90.0, 90.0));
  app.add_subcommand("accel", "longitudinal acceleration m/s^2 (negative brakes)")
      ->add_option("MPS2", a.accel_mps2)
      ->required()
      ->check(CLI::Range(-15.0, 15.0));
  app.add_subcommand("brake", "friction brake, fraction 0..1 of full braking")
      ->add_option("FRACTION", a.brake_fraction)
      ->required()
      ->check(CLI::Range(0.0, 1.0));
  app.add_subcommand("gear", "gear request")
      ->add_option("GEAR", a.gear, "P|R|N|D")
      ->required()
      ->check(CLI::IsMember({"P", "R", "N", "D", "p", "r", "n", "d"}));
  app.add_subcommand("hold", "keep sending the manual command (watchdog stays fed)")
      ->add_option("--for", a.hold_s, "seconds")
      ->required()
      ->check(CLI::Range(0.0, 3600.0));
}

// Runs the parsed subcommands in the order given; stops at the first failure.
int run_parsed(CLI::App& app, Args& a, Session& session) {
  for (CLI::App* sub : app.get_subcommands()) {
    const std::string name = sub->get_name();
    int rc = kOk;
    if (name == "status")
      rc = session.status();
    else if (name == "watch")
      rc = session.watch(a.watch_hz, a.watch_count);
    else if (name == "arm")
      rc = session.request(itf::RequestKind::kArm);
    else if (name == "disarm")
      rc = session.request(itf::RequestKind::kDisarm);
    else if (name == "engage")
      rc = session.request(itf::RequestKind::kEngage);
    else if (name == "disengage")
      rc = session.request(itf::RequestKind::kDisengage);
    else if (name == "reset")
      rc = session.request(itf::RequestKind::kReset);
    else if (name == "estop")
      rc = session.request(itf::RequestKind::kEstop);
    else if (name == "steer") {
      session.manual().steer_rad = a.steer_deg * M_PI / 180.0;
      rc = session.send("steer");
    } else if (name == "accel") {
      session.manual().accel_mps2 = a.accel_mps2;
      rc = session.send("accel");
    } else if (name == "brake") {
      session.manual().brake_fraction = a.brake_fraction;
      rc = session.send("brake");
    } else if (name == "gear") {
      session.manual().gear = itf::gear_from_string(a.gear);
      rc = session.send("gear");
    } else if (name == "hold") {
      rc = session.hold(a.hold_s);
    }
    if (rc != kOk) return rc;
  }
  return kOk;
}

int run_shell(Session& session) {
  CLI::App app{"zeusctl shell"};
  Args a;
  add_actions(app, a);
  app.add_subcommand("quit", "leave the shell");
  std::string line;
  const bool tty = isatty(STDIN_FILENO);
  int last = kOk;
  while ((tty ? (std::cout << "zeusctl> " << std::flush) : std::cout),
         std::getline(std::cin, line)) {
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    try {
      app.parse(line, false);
    } catch (const CLI::ParseError& e) {
      app.exit(e);
      continue;
    }
    if (app.got_subcommand("quit")) break;
    last = run_parsed(app, a, session);
  }
  return last;
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::cout << std::unitbuf;  // each line out at once, also into pipes (scripts, tmux logs)
  CLI::App app{"zeusctl: drive a zeus car by hand (all through zeusd's safety core)"};
  app.footer(
      "Actions run in order in one session, e.g.\n"
      "  zeusctl arm engage gear D steer 5 accel 0.5 hold --for 3 estop\n"
      "Exit status: 0 ok, 1 refused (the reason is printed), 2 zeusd not reachable.");
  Options o;
  Args a;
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
  add_actions(app, a);
  app.add_subcommand("shell", "read actions from stdin, one per line (one session)");
  app.require_subcommand(1, 0);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kOk : kUsage;
  }
  try {
    Session session(o);
    if (app.got_subcommand("shell")) return run_shell(session);
    return run_parsed(app, a, session);
  } catch (const std::exception& e) {
    std::cerr << "zeusctl: " << e.what() << "\n";
    return kNoDaemon;
  }
}
