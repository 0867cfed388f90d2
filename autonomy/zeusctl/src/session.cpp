#include "session.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <iostream>

#include "view.hpp"
#include "zeus/hal/clock.hpp"
#include "zeus/interface/text.hpp"
#include "zeus/interface/time.hpp"

namespace zeus::zeusctl {

std::atomic<bool> g_interrupted{false};

namespace {

using namespace std::chrono_literals;
namespace itf = zeus::interface;
using Clock = std::chrono::steady_clock;

constexpr auto kHeartbeatPeriod = 20ms;  // 50 Hz: five commands inside zeusd's 100 ms timeout
constexpr auto kGearTimeout = 3s;        // the shift itself takes ~0.1 s; the rest is load
constexpr auto kPoll = 5ms;

std::uint64_t total_rejections(const client::Status& s) {
  return s.rejected_not_commander + s.rejected_stale + s.rejected_replayed + s.rejected_future +
         s.rejected_invalid;
}

const char* verb_name(Verb v) {
  switch (v) {
    case Verb::kSteer:
      return "steer";
    case Verb::kAccel:
      return "accel";
    case Verb::kBrake:
      return "brake";
    default:
      return "gear";
  }
}

}  // namespace

Session::Session(const client::ClientConfig& config)
    : client_(config), heartbeat_([this](const std::stop_token& stop) { heartbeat_loop(stop); }) {
  // Said at once, whatever the session is doing (a shell waiting for the next line too).
  client_.on_lease_lost([](const std::string& why) {
    std::cout << "zeusctl: lease lost: " << why << " (zeusd takes no command of this session)\n";
  });
}

void Session::print_warnings() {
  for (const auto& w : client_.take_warnings()) {
    if (w.starts_with("lease lost")) continue;  // said by the callback above
    std::cerr << "zeusctl: warning: " << w << "\n";
  }
}

Session::~Session() {
  heartbeat_.request_stop();
  changed_.notify_all();
}

int Session::run(const Action& a) {
  switch (a.verb) {
    case Verb::kStatus:
      return status();
    case Verb::kWatch:
      return watch(a);
    case Verb::kArm:
      return arm();
    case Verb::kEngage:
      return engage();
    case Verb::kReset:
      return request(client::Request::kReset);
    case Verb::kDisarm:
      return stop_request(client::Request::kDisarm);
    case Verb::kDisengage:
      return stop_request(client::Request::kDisengage);
    case Verb::kEstop:
      return stop_request(client::Request::kEstop);
    case Verb::kSteer:
    case Verb::kAccel:
    case Verb::kBrake:
      return set(a);
    case Verb::kGear:
      return gear(a);
    case Verb::kHold:
      return hold(a.value);
    case Verb::kTf:
      return tf(a);
    case Verb::kShell:
    case Verb::kQuit:
    case Verb::kHelp:
      break;  // handled by the shell loop
  }
  return kOk;
}

int Session::finish() {
  std::string why;
  const auto s = client_.status();
  const bool engaged_now = engaged_ && (!s || s->mode == client::Mode::kEngaged);
  int rc = kOk;
  if (engaged_now) {
    // Disengage rather than go silent: zeusd then safe-stops at once and logs who asked,
    // instead of after the 100 ms command timeout as a fault-like event.
    std::cout << "zeusctl: leaving while engaged: disengage (zeusd brings the car to a stop)\n";
    rc = stop_request(client::Request::kDisengage);
  }
  stop_stream();
  return rc;
}

int Session::connect() {
  if (connected_) return kOk;
  const auto timeout = client_.config().reply_timeout;
  if (!client_.wait_for_daemon(timeout)) {
    print_warnings();
    std::cerr << "zeusctl: zeusd not found on DDS domain " << client_.config().dds.domain_id
              << " within " << timeout.count() << " ms\n";
    const std::string refused = client_.security_diagnosis();
    if (!refused.empty()) std::cerr << "zeusctl: DDS Security refused: " << refused << "\n";
    return kNoDaemon;
  }
  connected_ = true;
  print_warnings();
  return kOk;
}

int Session::request(client::Request kind) {
  if (int rc = connect(); rc != kOk) return rc;
  const auto reply = client_.request(kind);
  print_warnings();
  const char* name = safety::to_string(kind);
  if (reply.timed_out) {
    std::cerr << "zeusctl: " << name << ": " << reply.reason << "\n";
    return kNoDaemon;
  }
  const char* mode = reply.mode ? safety::to_string(*reply.mode) : "?";
  if (!reply) {
    std::cout << name << ": refused: " << reply.reason << " (state " << mode << ")\n";
    return kRefused;
  }
  std::cout << name << ": accepted (state " << mode << ")\n";
  return kOk;
}

int Session::arm() {
  if (int rc = connect(); rc != kOk) return rc;
  // A car left ARMED by an earlier session that has exited has no commander, and arming an
  // armed car is not a transition: disarm (always allowed) and arm again to take the lease.
  const auto s = status_after(0, client_.config().reply_timeout);
  if (s && s->mode == client::Mode::kArmed && s->commander_id.empty()) {
    std::cout << "arm: zeusd is ARMED with no commander (left so by an earlier session): "
                 "re-arming\n";
    if (int rc = request(client::Request::kDisarm); rc != kOk) return rc;
  }
  const int rc = request(client::Request::kArm);
  if (rc == kOk) start_stream();
  return rc;
}

int Session::engage() {
  if (int rc = connect(); rc != kOk) return rc;
  bool was_streaming;
  {
    std::lock_guard lock(mutex_);
    was_streaming = streaming_;
  }
  // zeusd engages only with a fresh command from the lease holder in hand: stream the manual
  // command first and wait until zeusd has counted one (or named its rejection).
  const auto s0 = status_after(0, client_.config().reply_timeout);
  const auto before = rejections();
  const auto accepted_before = s0 ? s0->commands_accepted : 0;
  start_stream();
  std::optional<std::string> rejected;
  const auto deadline = Clock::now() + 500ms;
  while (Clock::now() < deadline && !g_interrupted) {
    if ((rejected = my_rejection(before))) break;
    const auto s = client_.status();
    if (s && s->commands_accepted > accepted_before) break;
    std::this_thread::sleep_for(kPoll);
  }
  const int rc = request(client::Request::kEngage);
  if (rc != kOk) {
    if (rejected) std::cout << "engage: the manual command was refused too: " << *rejected << "\n";
    if (!was_streaming) stop_stream();
    return rc;
  }
  engaged_ = true;
  engaged_at_ns_ = hal::realtime_ns();
  return kOk;
}

int Session::stop_request(client::Request kind) {
  const int rc = request(kind);
  if (rc == kOk) {
    engaged_ = false;
    stop_stream();
  }
  return rc;
}

// A car whose profile has no gear command cannot shift by wire: said at once, from zeusd's
// status, instead of asking and waiting for a gear that never comes.
int Session::gear(const Action& a) {
  if (int rc = connect(); rc != kOk) return rc;
  const auto s = status_after(0, client_.config().reply_timeout);
  if (!s) {
    std::cerr << "zeusctl: gear: no status from zeusd\n";
    return kNoDaemon;
  }
  client::Command asked;
  asked.gear = a.gear;
  if (const auto why = client::unsupported(asked, s->capabilities)) {
    std::cout << "gear: refused: " << why->substr(std::string_view("gear: ").size()) << "\n";
    return kRefused;
  }
  return set(a);
}

int Session::set(const Action& a) {
  bool streaming;
  {
    std::lock_guard lock(mutex_);
    ManualCommand& m = manual_;
    switch (a.verb) {
      case Verb::kSteer:
        m.steer_deg = a.value;
        break;
      case Verb::kAccel:  // driving against the brake makes no sense: accelerating lifts it
        m.accel_mps2 = a.value;
        if (a.value > 0) m.brake_fraction = 0.0;
        break;
      case Verb::kBrake:  // and braking lifts the throttle
        m.brake_fraction = a.value;
        if (a.value > 0) m.accel_mps2 = std::min(m.accel_mps2, 0.0);
        break;
      default:
        m.gear = a.gear;
        break;
    }
    ++version_;
    streaming = streaming_;
  }
  changed_.notify_all();
  const std::string what = verb_name(a.verb);
  if (!streaming) return send_once(what);
  int rc = confirm(what);
  if (rc == kOk && a.verb == Verb::kGear && engaged_) rc = wait_for_gear(a.gear);
  return rc;
}

// Not streaming (not armed by this session): one command, as asked; zeusd's reply says why not.
int Session::send_once(const std::string& what) {
  if (int rc = connect(); rc != kOk) return rc;
  const auto s0 = status_after(0, client_.config().reply_timeout);
  if (!s0) {
    std::cerr << "zeusctl: " << what << ": no status from zeusd\n";
    return kNoDaemon;
  }
  const auto before = rejections();
  ManualCommand m;
  {
    std::lock_guard lock(mutex_);
    m = manual_;
    manual_.gear.reset();  // a one-off gear request is asked once
  }
  {
    std::lock_guard lock(send_mutex_);
    send_locked(m);
  }
  return await_accepted(what, m, before, s0->commands_accepted, s0->stamp_ns - 1);
}

// Streaming: the heartbeat carries the change; confirm zeusd took a command sent after it.
int Session::confirm(const std::string& what) {
  const auto before = rejections();
  const auto s0 = client_.status();
  const auto accepted_before = s0 ? s0->commands_accepted : 0;
  const auto timeout = client_.config().reply_timeout;
  if (!wait_sent(timeout)) {
    std::cerr << "zeusctl: " << what << ": the heartbeat did not send it\n";
    return kNoDaemon;
  }
  const std::int64_t sent_ns = hal::realtime_ns();
  ManualCommand m;
  {
    std::lock_guard lock(mutex_);
    m = manual_;
  }
  return await_accepted(what, m, before, accepted_before, sent_ns);
}

// Polls the supervisor status until zeusd counts one more accepted command in a status stamped
// after `after_ns`, or reports this session's command rejected, for reply_timeout.
int Session::await_accepted(const std::string& what, const ManualCommand& m,
                            std::uint64_t rejections_before, std::uint64_t accepted_before,
                            std::int64_t after_ns) {
  const auto deadline = Clock::now() + client_.config().reply_timeout;
  while (Clock::now() < deadline && !g_interrupted) {
    if (const auto why = my_rejection(rejections_before)) {
      std::cout << what << ": refused: " << *why << "\n";
      return kRefused;
    }
    const auto s = client_.status();
    if (s && s->stamp_ns > after_ns && s->commands_accepted > accepted_before) {
      std::cout << what << ": sent (" << describe(m) << ")\n";
      return kOk;
    }
    std::this_thread::sleep_for(kPoll);
  }
  if (g_interrupted) return kInterrupted;
  std::cerr << "zeusctl: " << what << ": no confirmation from zeusd\n";
  return kNoDaemon;
}

int Session::wait_for_gear(vehicle::Gear gear) {
  const auto deadline = Clock::now() + kGearTimeout;
  std::string why;
  while (Clock::now() < deadline && !g_interrupted) {
    const auto v = client_.vehicle_state();
    if (v && v->gear == gear) {
      std::cout << "gear: vehicle in " << vehicle::to_string(gear) << "\n";
      return kOk;
    }
    if (!still_engaged(why)) {
      std::cout << "gear: refused: zeusd left ENGAGED (" << why << ")\n";
      return kRefused;
    }
    std::this_thread::sleep_for(kPoll);
  }
  if (g_interrupted) return kInterrupted;
  double brake = 0;
  {
    std::lock_guard lock(mutex_);
    if (manual_.gear == gear) manual_.gear.reset();  // stop asking
    brake = manual_.brake_fraction;
  }
  const auto v = client_.vehicle_state();
  std::cout << fmt::format(
      "gear: refused: the vehicle is still in {} after {} s (zeusd shifts only at standstill "
      "with the brake held; speed {:.2f} m/s, brake {:.2f})\n",
      v ? vehicle::to_string(v->gear) : "?",
      std::chrono::duration_cast<std::chrono::seconds>(kGearTimeout).count(),
      v ? v->speed_mps : 0.0, brake);
  return kRefused;
}

int Session::hold(double seconds) {
  if (int rc = connect(); rc != kOk) return rc;
  bool was_streaming;
  {
    std::lock_guard lock(mutex_);
    was_streaming = streaming_;
  }
  const auto before = rejections();
  const bool lost_before = client_.lease_lost().has_value();
  start_stream();
  std::cout << fmt::format("hold: sending the manual command at 50 Hz for {:.1f} s\n", seconds);
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(seconds));
  std::string why;
  int rc = kOk;
  while (Clock::now() < end) {
    if (g_interrupted) {
      rc = kInterrupted;
      break;
    }
    if (const auto lost = client_.lease_lost(); lost && !lost_before) {
      std::cout << "hold: stopped: lease lost (" << *lost << ")\n";
      engaged_ = false;
      rc = kRefused;
      break;
    }
    if (const auto r = my_rejection(before)) {
      std::cout << "hold: refused: " << *r << "\n";
      rc = kRefused;
      break;
    }
    if (!still_engaged(why)) {
      std::cout << "hold: zeusd left ENGAGED (" << why << ")\n";
      engaged_ = false;
      rc = kRefused;
      break;
    }
    std::this_thread::sleep_for(kPoll);
  }
  if (!was_streaming) stop_stream();
  if (rc == kOk) std::cout << "hold: done\n";
  return rc;
}

int Session::status() {
  connect();
  // Status and state are transient-local: a fresh reader gets the latest at once.
  const auto deadline = Clock::now() + client_.config().reply_timeout;
  while (Clock::now() < deadline && !(client_.status() && client_.vehicle_state())) {
    std::this_thread::sleep_for(10ms);
  }
  print_warnings();
  std::cout << render_status(client_.status(), client_.vehicle_state(), hal::realtime_ns(),
                             client_.id(), supervisor());
  return client_.status() ? kOk : kNoDaemon;
}

int Session::tf(const Action& a) {
  connect();
  // Transient local: a fresh reader gets zeusd's one sample at once.
  const bool received = client_.wait_for_static_transforms(client_.config().reply_timeout);
  print_warnings();
  if (a.tf_parent.empty()) {
    std::cout << render_transforms(client_.static_transforms());
    return received ? kOk : kNoDaemon;
  }
  if (!received) {
    std::cout << render_transforms({});
    return kNoDaemon;
  }
  const auto t = client_.lookup_transform(a.tf_parent, a.tf_child);
  if (!t) {
    std::cout << fmt::format("tf: no chain of zeusd's transforms joins {} and {}\n",
                             itf::printable(a.tf_parent, 64), itf::printable(a.tf_child, 64));
    std::cout << render_transforms(client_.static_transforms());
    return kRefused;
  }
  std::cout << render_lookup(a.tf_parent, a.tf_child, *t);
  return kOk;
}

int Session::watch(const Action& a) {
  const bool tty = isatty(STDOUT_FILENO);
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / a.watch_hz));
  auto next = Clock::now();
  for (int i = 0; !g_interrupted && (a.watch_count == 0 || i < a.watch_count); ++i) {
    print_warnings();
    const std::string view = render_status(client_.status(), client_.vehicle_state(),
                                           hal::realtime_ns(), client_.id(), supervisor());
    // Home + clear-to-end keeps the picture in place without flicker.
    std::cout << (tty ? "\033[H\033[J" : "\n") << view << std::flush;
    next += period;
    std::this_thread::sleep_until(next);
  }
  return kOk;
}

void Session::start_stream() {
  {
    std::lock_guard lock(mutex_);
    streaming_ = true;
    ++version_;
  }
  changed_.notify_all();
}

void Session::stop_stream() {
  {
    std::lock_guard lock(mutex_);
    streaming_ = false;
  }
  changed_.notify_all();
}

void Session::heartbeat_loop(const std::stop_token& stop) {
  std::unique_lock lock(mutex_);
  auto next = Clock::now();
  while (!stop.stop_requested()) {
    std::uint64_t seen = version_;
    if (streaming_) {
      const ManualCommand m = manual_;
      seen = version_;
      lock.unlock();
      {
        std::lock_guard send(send_mutex_);
        send_locked(m);
      }
      const auto v = m.gear ? client_.vehicle_state() : std::nullopt;
      lock.lock();
      // A gear is asked for until the car reports it, then the request stops.
      if (v && v->gear == *m.gear && manual_.gear == m.gear) manual_.gear.reset();
      sent_version_ = seen;
      changed_.notify_all();
      const auto now = Clock::now();
      next += kHeartbeatPeriod;
      if (next <= now) next = now + kHeartbeatPeriod;  // after a stall: no burst
    } else {
      next = Clock::now() + kHeartbeatPeriod;
    }
    // Wakes early on a change, so a new command goes out at once.
    changed_.wait_until(lock, stop, next, [&] { return version_ != seen; });
  }
}

void Session::send_locked(const ManualCommand& m) {
  client::Command c;
  c.steer_rad = m.steer_deg * M_PI / 180.0;
  c.accel_mps2 = m.accel_mps2;
  c.brake_fraction = m.brake_fraction;
  c.gear = m.gear;
  client_.send(c);
}

bool Session::wait_sent(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  const auto target = version_;
  return changed_.wait_for(lock, timeout, [&] { return !streaming_ || sent_version_ >= target; }) &&
         streaming_;
}

std::optional<client::Status> Session::status_after(std::int64_t since_ns,
                                                    std::chrono::milliseconds timeout) const {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    auto s = client_.status();
    if (s && s->stamp_ns > since_ns) return s;
    if (Clock::now() >= deadline || g_interrupted) return s;
    std::this_thread::sleep_for(kPoll);
  }
}

// The latest rejection zeusd counted since `before`, if it names this client (the authority
// names the sender, "from <GUID>", in every rejection it reports).
std::optional<std::string> Session::my_rejection(std::uint64_t before) const {
  const auto s = client_.status();
  if (!s || total_rejections(*s) <= before) return std::nullopt;
  if (s->last_rejection.find("from " + client_.id()) == std::string::npos) return std::nullopt;
  return s->last_rejection;
}

std::uint64_t Session::rejections() const {
  const auto s = client_.status();
  return s ? total_rejections(*s) : 0;
}

std::string Session::supervisor() const {
  const std::string id = client_.supervisor_id();
  return id.empty() ? std::string() : id + " (" + client_.supervisor_source() + ")";
}

std::string Session::describe(const ManualCommand& m) const {
  return fmt::format("steer {:.1f} deg, accel {:g} m/s^2, brake {:g}{}", m.steer_deg, m.accel_mps2,
                     m.brake_fraction,
                     m.gear ? fmt::format(", gear {}", vehicle::to_string(*m.gear)) : "");
}

// False once a status stamped well after our engage shows another mode (watchdog, override,
// fault, someone's estop); `why` then says which.
bool Session::still_engaged(std::string& why) const {
  if (!engaged_) return true;
  const auto s = client_.status();
  constexpr std::int64_t kInFlightNs = 200'000'000;
  if (!s || s->stamp_ns < engaged_at_ns_ + kInFlightNs || s->mode == client::Mode::kEngaged) {
    return true;
  }
  why = std::string("now ") + safety::to_string(s->mode);
  for (std::size_t i = 0; i < s->faults.size(); ++i) why += (i ? ", " : "; faults ") + s->faults[i];
  return false;
}

}  // namespace zeus::zeusctl
