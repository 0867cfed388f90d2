#include "zeus/daemon/daemon.hpp"

#include <fmt/format.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/epoll.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "zeus/can/open_bus.hpp"
#include "zeus/daemon/bus_intake.hpp"
#include "zeus/daemon/bus_recorder.hpp"
#include "zeus/daemon/deadline_monitor.hpp"
#include "zeus/daemon/event_loop.hpp"
#include "zeus/daemon/local_stop_server.hpp"
#include "zeus/daemon/process_threads.hpp"
#include "zeus/daemon/sensor_hub.hpp"
#include "zeus/daemon/shutdown_sequencer.hpp"
#include "zeus/daemon/status_report.hpp"
#include "zeus/daemon/step_log.hpp"
#include "zeus/daemon/step_scheduler.hpp"
#include "zeus/daemon/systemd_notifier.hpp"
#include "zeus/interface/text.hpp"
#include "zeus/link/daemon_link.hpp"
#include "zeus/safety/core.hpp"
#include "zeus/vehicle/profile.hpp"
#include "zeus/vehicle_adapter/decoder.hpp"
#include "zeus/vehicle_adapter/encoder.hpp"
#include "zeus/vehicle_adapter/profile.hpp"
#include "zeus/vehicle_adapter/tx_decoder.hpp"

namespace zeus::daemon {

namespace {

vehicle_adapter::SafetyProfile load_vehicle(const DaemonConfig& config) {
  vehicle::LoadOptions options;
  if (!config.dbc.empty()) options.dbc_override = config.dbc;
  auto profile = vehicle_adapter::load_profile(config.profile, options);
  if (!profile) {
    throw StartupError(fmt::format("{}: key 'vehicle.profile': cannot load '{}': {}",
                                   config.source.string(), config.profile.string(),
                                   profile.error_message()));
  }
  return std::move(profile).value();
}

// A request for the core: from a client (reply goes back over DDS) or injected by zeusd
// itself (shutdown, lost commander), which is only logged.
struct PendingRequest {
  safety::Request request = safety::Request::kArm;
  std::optional<link::IncomingRequest> from_client;
  std::optional<LocalStopRequest> from_local;  // the local stop socket: answered there
  std::string why;                             // for injected ones
};

std::optional<safety::Request> to_request(interface::LocalVerb verb) {
  switch (verb) {
    case interface::LocalVerb::kEstop:
      return safety::Request::kEstop;
    case interface::LocalVerb::kDisengage:
      return safety::Request::kDisengage;
    case interface::LocalVerb::kReset:
      return safety::Request::kReset;
    case interface::LocalVerb::kId:
      break;
  }
  return std::nullopt;
}

// zeusd's own requests wait at most this many at a time (each kind once): they are stops.
constexpr std::size_t kMaxInjected = 4;

}  // namespace

struct Daemon::Impl {
  DaemonConfig config;
  RunOptions options;
  // Block the signals before any thread exists (Cyclone, drivers) so only signalfd sees them.
  SignalSet signals{{SIGTERM, SIGINT, SIGHUP, SIGUSR1}};
  vehicle_adapter::SafetyProfile profile;
  std::optional<vehicle_adapter::ProfileEncoder> encoder;
  std::optional<vehicle_adapter::FeedbackDecoder> decoder;
  std::optional<vehicle_adapter::ProfileCommandDecoder> command_decoder;  // the TX decode check
  safety::Config safety_config;
  safety::State state;
  std::unique_ptr<can::CanBus> bus;
  std::optional<BusIntake> intake;  // the bus's side of each step's Inputs
  // One step at a time: the loop's handlers and a command arriving on Cyclone's thread (which
  // steps right there, saving a thread wake-up) take it. Declared before `link`, whose
  // destructor waits for a running callback.
  std::mutex step_mutex;
  bool running = false;  // under step_mutex: arrivals are ignored before run() and after it
  std::unique_ptr<link::DaemonLink> link;
  std::set<pid_t> dds_threads;  // started by Cyclone while the link was opened
  SensorHub sensors;
  EventLoop loop;
  std::optional<StepScheduler> scheduler;
  OneShotTimer step_timer;
  OneShotTimer watchdog_timer;
  std::int64_t watched_command_ns = 0;
  std::uint64_t watchdog_steps = 0;
  std::int64_t last_command_stamp_ns = 0;
  DeadlineMonitor monitor;
  WatchdogGate gate;
  SystemdNotifier notifier;
  ShutdownSequencer shutdown;
  BusRecorder recorder;
  StatusReport status;

  std::vector<safety::RxEvent> rx_events;
  bool report_changed = false;
  // zeusd's own stop requests for the next step; clients' wait in the link (per sender,
  // bounded, stops first) until a step has room for them.
  std::vector<PendingRequest> injected;
  std::optional<LocalStopServer> local_stop;
  std::vector<PendingRequest> local_requests;  // at most LocalStopServer::kMaxConnections
  StepLog log;  // what a step (or any handler holding step_mutex) says, emitted after it
  std::uint64_t requests_dropped_logged = 0;
  std::int64_t next_drop_report_ns = 0;
  std::uint32_t overruns_to_report = 0;
  std::uint64_t tx_failures = 0;
  std::int64_t next_status_ns = 0;
  std::int64_t next_supervisor_ns = 0;
  bool feedback_complete = false;
  std::atomic<bool> exit_now = false;
  int exit_code = 0;

  Impl(DaemonConfig cfg, RunOptions opts)
      : config(std::move(cfg)),
        options(std::move(opts)),
        profile(load_vehicle(config)),
        monitor(config.control_period_ns()),
        shutdown(static_cast<std::int64_t>(config.shutdown_timeout_s * 1e9)),
        recorder("can") {
    gate.period_ns = config.control_period_ns();
    gate.max_overrun_streak = config.overrun_streak_unhealthy;
    build_safety_config();
    open_bus();
    if (config.link.enabled) open_link();
    open_local_stop();
    start_drivers();
    const auto record = options.record_path.empty() ? config.recording.path : options.record_path;
    if (!record.empty()) start_recording(record);
    StepLog::emit(log.take());  // nothing steps yet (running is false)
  }

  void build_safety_config() {
    auto created = vehicle_adapter::ProfileEncoder::create(profile, config.control_period_ns());
    if (!created) {
      throw StartupError(fmt::format("{}: profile '{}' does not fit control.rate_hz {}: {}",
                                     config.source.string(), profile.car.yaml_path.string(),
                                     config.control_rate_hz, created.error_message()));
    }
    encoder.emplace(std::move(created).value());
    decoder.emplace(profile.car);
    command_decoder.emplace(profile.car);
    safety_config.limits = profile.limits;
    for (const auto& driver : config.drivers) {
      safety_config.limits.health_rules.push_back({driver.name, driver.reaction});
    }
    safety_config.period_ns = config.control_period_ns();
    safety_config.rx = profile.rx_messages();
    safety_config.tx_whitelist = profile.tx_whitelist();
    safety_config.encoder = &*encoder;
    safety_config.decoder = &*command_decoder;
    if (auto problem = safety::validate(safety_config)) {
      throw StartupError(fmt::format("{}: profile '{}' is not usable by the safety core: {}",
                                     config.source.string(), profile.car.yaml_path.string(),
                                     *problem));
    }
  }

  void open_bus() {
    // Every frame, no filters: frames with our own TX ids must be seen (another sender), and
    // neither backend delivers a node's own frames. Error frames come back too, so a
    // controller state that changes twice between two receives is still seen.
    can::BusOptions bus_options;
    bus_options.deliver_error_frames = true;
    intake.emplace(safety_config.tx_whitelist);
    try {
      bus = can::open_bus(config.bus_uri, bus_options);
      recorder.set_interface(bus->name());  // "vcan0", "bench": what candump would print
    } catch (const std::exception& e) {
      throw StartupError(fmt::format("{}: key 'can.bus': {}", config.source.string(), e.what()));
    }
  }

  void open_link() {
    link::LinkConfig link_config;
    link_config.dds.domain_id = config.link.domain_id;
    link_config.authority.max_command_age_ns =
        static_cast<std::int64_t>(config.link.max_command_age_s * 1e9);
    link_config.adapter.wheelbase_m = profile.limits.wheelbase_m;
    link_config.adapter.steer_ratio = profile.limits.steer_ratio;
    link_config.adapter.full_brake_decel_mps2 = profile.limits.brake_decel_max_mps2;
    const auto threads_before = process_thread_ids();
    try {
      link = std::make_unique<link::DaemonLink>(link_config);
    } catch (const std::exception& e) {
      throw StartupError(fmt::format("DDS link (domain {}): {}", config.link.domain_id, e.what()));
    }
    // Only Cyclone starts threads while the participant is created (the drivers start later).
    for (const pid_t tid : process_thread_ids()) {
      if (!threads_before.contains(tid)) dds_threads.insert(tid);
    }
    // A fresh command or a request may step at once (the scheduler decides); events
    // (rejections, liveliness) wait for the next step, so a rejected client sending fast
    // cannot make zeusd step faster.
    link->set_input_callback([this](link::DaemonLink::Input what) {
      if (what != link::DaemonLink::Input::kEvent) on_link_input();
    });
  }

  void start_drivers() { sensors.start(config, link.get()); }

  // The operator's stop path without DDS (zeus/interface/local_stop.hpp).
  void open_local_stop() {
    if (config.link.stop_socket.empty()) {
      log.warn(
          "local_stop_socket none (link.stop_socket is \"\": an operator has no stop path "
          "without DDS)");
      return;
    }
    const std::filesystem::path path = config.link.stop_socket == "auto"
                                           ? interface::default_stop_socket(config.link.domain_id)
                                           : std::filesystem::path(config.link.stop_socket);
    try {
      local_stop.emplace(path, [this](int fd) { loop.remove(fd); });
    } catch (const std::exception& e) {
      throw StartupError(
          fmt::format("{}: key 'link.stop_socket': value '{}': {} (a writable path, "
                      "or \"\" for none)",
                      config.source.string(), config.link.stop_socket, e.what()));
    }
  }

  void on_local_accept() {
    for (const int fd : local_stop->accept_connections()) {
      loop.add(fd, EPOLLIN,
               [this, fd](std::uint32_t) { locked_run([this, fd] { on_local_readable(fd); }); });
    }
  }

  // A request on the local socket: "id" is answered at once; a stop (or reset) is a request
  // for the core like a DDS one, first in the next step (pulled in at once where the profile
  // steps on arrival), answered after it.
  void on_local_readable(int fd) {
    const auto request = local_stop->read(fd);
    if (!request) return;
    log.info("local_request request={} pid={} uid={} gid={} socket={}",
             interface::to_string(request->verb), request->peer.pid, request->peer.uid,
             request->peer.gid, local_stop->path().string());
    const auto core_request = to_request(request->verb);
    if (!core_request) {
      local_stop->answer(request->connection,
                         link ? interface::local_id_line(link->participant_id())
                              : interface::local_error_line("zeusd's DDS link is disabled"));
      return;
    }
    if (shutdown.stopping() && !ShutdownSequencer::allowed_while_stopping(*core_request)) {
      local_stop->answer(request->connection,
                         interface::local_reply_line(false, safety::to_string(state.mode),
                                                     "zeusd is shutting down"));
      return;
    }
    local_requests.push_back({*core_request, std::nullopt, request, "local operator"});
    const std::int64_t now = monotonic_now_ns();
    if (scheduler->arrival(now)) step_or_wait(now);
  }

  void start_recording(const std::filesystem::path& path) {
    try {
      recorder.start(path);
      log.info("recording_started path={}", path.string());
    } catch (const std::exception& e) {
      log.error("recording_failed {}", e.what());
    }
  }

  // ---- inputs -------------------------------------------------------------------------------

  // Feedback is stamped with its receive time (kernel / vbus stamp), not the drain time: a
  // frame that waited in the queue while zeusd stalled must look as old as it is.
  void drain_bus() {
    intake->begin_drain({monotonic_now_ns(), realtime_now_ns()});
    while (auto frame = bus->receive(std::chrono::nanoseconds(0))) {
      recorder.write(*frame, FrameOrigin::kReceived);
      intake->on_bus_state(bus->state());
      const std::int64_t received_ns = intake->on_frame(*frame);
      if (auto event = decoder->decode(*frame, received_ns)) {
        rx_events.push_back(*event);
        report_changed = true;
      }
    }
    intake->on_bus_state(bus->state());  // error frames consumed by the last receive
  }

  void on_signal() {
    while (auto signo = signals.next()) {
      if (*signo == SIGUSR1) {
        toggle_recording();
      } else if (*signo == SIGHUP) {
        log.info("sighup_ignored reason=\"restart zeusd to apply a new config\"");
      } else {
        begin_shutdown(*signo);
      }
    }
  }

  void toggle_recording() {
    if (recorder.active()) {
      log.info("recording_stopped path={} frames={}", recorder.path().string(), recorder.frames());
      recorder.stop();
    } else {
      start_recording(BusRecorder::timestamped_path(config.recording.directory, realtime_now_ns()));
    }
  }

  void begin_shutdown(int signo) {
    const bool first = !shutdown.stopping();
    const auto request = shutdown.begin(state.mode, monotonic_now_ns());
    if (!first) {
      log.warn("shutdown_pending signal={} mode={} reason=\"still bringing the car to a stop\"",
               strsignal(signo), safety::to_string(state.mode));
      return;
    }
    log.info("shutdown_requested signal={} mode={}", strsignal(signo),
             safety::to_string(state.mode));
    notifier.stopping(fmt::format("stopping (mode {})", safety::to_string(state.mode)));
    if (request) inject(*request, "shutdown");
  }

  // zeusd's own stop request for the next step (each kind once: they are idempotent stops).
  void inject(safety::Request request, std::string why) {
    for (const auto& i : injected) {
      if (i.request == request) return;
    }
    if (injected.size() < kMaxInjected) {
      injected.push_back({request, std::nullopt, std::nullopt, std::move(why)});
    }
  }

  // Takes what the link holds for this step: the newest command, requests up to the room
  // left in `taken` (stops first), the lease in force, and its events.
  // `step_ns` is the time the core is given: a command that arrived after it (while the bus was
  // drained) is stamped no later, or the core would reject it as from the future.
  void collect_link(std::optional<safety::Command>& command, std::uint64_t& lease,
                    std::vector<PendingRequest>& taken, std::int64_t step_ns) {
    if (!link) return;
    link->tick();
    const std::size_t room =
        safety::kMaxRequestsPerStep - std::min(taken.size(), safety::kMaxRequestsPerStep);
    link::LinkInputs in = link->take_inputs(room);
    lease = in.lease;
    if (auto& authorized = in.command) {
      // Age a command from when the client made it if that is earlier than its arrival: time
      // spent in transit counts against it (the safer reading). Never before the previous
      // command's stamp (the core requires order) nor in the future.
      const std::int64_t mono_now = monotonic_now_ns();
      const std::int64_t made_mono =
          authorized->sender_stamp_wall_ns - (realtime_now_ns() - mono_now);
      std::int64_t stamp = std::min(authorized->command.stamp_ns, made_mono);
      stamp = std::max(stamp, last_command_stamp_ns);
      authorized->command.stamp_ns = std::min(stamp, step_ns);
      last_command_stamp_ns = authorized->command.stamp_ns;
      command = authorized->command;
    }
    for (auto& request : in.requests) {
      if (shutdown.stopping() && !ShutdownSequencer::allowed_while_stopping(request.request)) {
        link->refuse(request, "zeusd is shutting down", state.mode);
        continue;
      }
      taken.push_back({request.request, std::move(request), std::nullopt, ""});
    }
    for (const auto& event : link->take_events()) {
      // The detail may quote a remote participant (its commander name): escaped, one line.
      log.info("link_event kind={} participant={} detail=\"{}\"{}", link::to_string(event.kind),
               interface::printable(event.participant), interface::printable(event.detail),
               event.repeats > 1 ? fmt::format(" repeats={}", event.repeats) : std::string());
      // The commander vanished (process died, network down): don't wait for the command
      // timeout to notice, start the safe stop now (at the next step: this one is decided).
      if (event.kind == link::LinkEvent::Kind::kLeaseLost && state.mode == safety::Mode::kEngaged &&
          event.lease_end != link::LeaseEnd::kReleased) {
        inject(safety::Request::kDisengage, "commander lost");
      }
    }
    report_dropped_requests();
  }

  // Requests dropped by the link (a sender over its rate or queue bound): once a second at
  // most, so a flood costs one line, not one per request.
  void report_dropped_requests() {
    const std::int64_t now = monotonic_now_ns();
    if (now < next_drop_report_ns) return;
    const std::uint64_t dropped = link->stats().requests_dropped;
    if (dropped == requests_dropped_logged) return;
    log.warn(
        "requests_dropped count={} total={} (a participant over its request rate or with "
        "too many waiting)",
        dropped - requests_dropped_logged, dropped);
    requests_dropped_logged = dropped;
    next_drop_report_ns = now + 1'000'000'000;
  }

  // Every loop handler runs under the step mutex; what it logged is written after releasing it.
  void locked_run(const std::function<void()>& handler) {
    StepLog::Batch said;
    {
      std::lock_guard lock(step_mutex);
      handler();
      if (local_stop) local_stop->reap();  // this thread's job: the loop's fds
      said = log.take();
    }
    StepLog::emit(said);
  }

  // ---- the control step ---------------------------------------------------------------------

  void on_step_timer() {
    if (step_timer.consume()) step_or_wait(monotonic_now_ns());
  }

  // A command or request arrived (on Cyclone's receive thread): step right here when the
  // scheduler allows it, so the command reaches the bus after the DDS hop instead of waiting
  // for the next period, and without waking the loop's thread first.
  void on_link_input() {
    StepLog::Batch said;
    {
      std::lock_guard lock(step_mutex);
      if (!running) return;
      const std::int64_t now = monotonic_now_ns();
      if (scheduler->arrival(now)) step_or_wait(now);
      said = log.take();
    }
    StepLog::emit(said);  // after the step, outside the mutex
  }

  void step_or_wait(std::int64_t now_ns) {
    if (scheduler->due(now_ns)) {
      scheduled_step(now_ns);
    } else {
      step_timer.arm_at(scheduler->deadline_ns());
    }
  }

  void scheduled_step(std::int64_t now_ns) {
    const ScheduledStep step = scheduler->begin(now_ns);
    const bool carried_command = control_step(step.deadline_ns, step.expirations, false);
    scheduler->end(carried_command);
    step_timer.arm_at(scheduler->deadline_ns());
    arm_watchdog(scheduler->deadline_ns());
  }

  // The command watchdog fires between two ticks: step once more right then, so the safe stop
  // starts at timeout + wake-up latency instead of up to one period later. Only when the
  // newest command is still the one that timed out (a new one re-arms the timer).
  void on_watchdog() {
    if (!watchdog_timer.consume()) return;
    if (state.mode != safety::Mode::kEngaged || !state.last_command ||
        state.last_command->stamp_ns != watched_command_ns) {
      return;
    }
    ++watchdog_steps;
    control_step(monotonic_now_ns(), 1, true);
    arm_watchdog(scheduler->deadline_ns());
  }

  void arm_watchdog(std::int64_t next_tick_ns) {
    if (state.mode != safety::Mode::kEngaged || !state.last_command) {
      if (watchdog_timer.armed()) watchdog_timer.cancel();
      return;
    }
    // Never sooner than half a period after the previous step (the core's TX rate check).
    const std::int64_t expiry_ns =
        std::max(state.last_command->stamp_ns + safety_config.limits.command_timeout_ns + 1,
                 scheduler->earliest_ns());
    if (expiry_ns >= next_tick_ns) {  // the regular tick comes first and will see it
      if (watchdog_timer.armed()) watchdog_timer.cancel();
      return;
    }
    watched_command_ns = state.last_command->stamp_ns;
    watchdog_timer.arm_at(expiry_ns);
  }

  // One pass of read, decide, send. Returns whether it consumed a fresh command.
  bool control_step(std::int64_t deadline_ns, std::uint64_t expirations, bool watchdog_step) {
    const std::int64_t started_ns = monotonic_now_ns();
    scheduler->started(started_ns);  // the next step keeps half a period from the core's now

    drain_bus();
    std::optional<safety::Command> command;
    std::uint64_t lease = 0;
    // zeusd's own stops first, then the link's (stops first), at most what the core takes.
    std::vector<PendingRequest> taken = std::exchange(injected, {});
    while (!local_requests.empty() && taken.size() < safety::kMaxRequestsPerStep) {
      taken.push_back(std::move(local_requests.front()));
      local_requests.erase(local_requests.begin());
    }
    collect_link(command, lease, taken, started_ns);
    std::vector<safety::Request> requests;
    requests.reserve(taken.size());
    for (const auto& t : taken) requests.push_back(t.request);
    const std::vector<hal::DriverHealth> health = sensors.snapshot(started_ns, log);

    safety::Inputs inputs;
    inputs.command = command;
    inputs.requests = requests;
    inputs.lease = lease;
    if (report_changed) inputs.report = decoder->report();
    inputs.rx_events = rx_events;
    inputs.health = health;
    inputs.deadline_overruns = overruns_to_report;
    inputs.foreign_frames = intake->foreign_frames();
    inputs.foreign_id = intake->foreign_id();
    inputs.bus_health = intake->bus_health();

    const safety::StepResult result = safety::step(safety_config, state, inputs, started_ns);
    const safety::Mode before = state.mode;
    state = result.state;
    rx_events.clear();
    intake->end_step(bus->state());
    report_changed = false;
    overruns_to_report = 0;

    send_frames(result.outputs);
    // The gap to the next step counts from when these frames went out, not only from the
    // core's now: a step preempted before its sends would otherwise put its frames closer to
    // the next step's on the wire than the core allowed (seen under load: 0.23 ms at 1 kHz).
    scheduler->started(monotonic_now_ns());
    answer_requests(taken, result.outputs);
    report(before, result.outputs, started_ns);

    recorder.flush();
    const std::int64_t finished_ns = monotonic_now_ns();
    if (watchdog_step) {
      log.info("watchdog_step command_age_ms={:.2f}",
               static_cast<double>(result.outputs.command_age_ns) / 1e6);
    } else if (monitor.record({deadline_ns, started_ns, finished_ns, expirations})) {
      // Reported to the core on the next step (this one is already decided).
      overruns_to_report += static_cast<std::uint32_t>(expirations > 1 ? expirations - 1 : 1);
    }
    if (gate.healthy(monitor.stats(), finished_ns)) notifier.pet_watchdog(finished_ns);

    if (shutdown.may_exit(state.mode, finished_ns)) {
      if (shutdown.timed_out()) {
        log.critical("shutdown_timeout mode={} timeout_s={} reason=\"car not stopped in time\"",
                     safety::to_string(state.mode), config.shutdown_timeout_s);
        exit_code = 1;
      } else {
        log.info("shutdown_complete mode={}", safety::to_string(state.mode));
      }
      exit_now = true;
    }
    return command.has_value();
  }

  void send_frames(const safety::Outputs& outputs) {
    const std::int64_t wall_ns = realtime_now_ns();
    for (const auto& frame : outputs.frames) {
      const can::SendResult sent = bus->send(frame);
      if (sent == can::SendResult::kSent || sent == can::SendResult::kQueued) {
        dbc::CanFrame stamped = frame;
        stamped.stamp_ns = wall_ns;
        recorder.write(stamped, FrameOrigin::kSent);
      } else {
        ++tx_failures;
        log.warn("tx_failed id=0x{:X} result={} error=\"{}\"", frame.id, can::to_string(sent),
                 bus->last_error());
      }
    }
  }

  void answer_requests(const std::vector<PendingRequest>& taken, const safety::Outputs& outputs) {
    for (std::size_t i = 0; i < taken.size() && i < outputs.replies.size(); ++i) {
      const auto& reply = outputs.replies[i];
      const auto& pending = taken[i];
      // A client's name is what it chose to send: escaped, never a line of its own.
      const std::string who = interface::printable(
          pending.from_client ? pending.from_client->client_name : pending.why, 64);
      if (pending.from_local && local_stop) {
        local_stop->answer(
            pending.from_local->connection,
            interface::local_reply_line(reply.accepted, safety::to_string(reply.mode_after),
                                        safety::to_string(reply.reason)));
      }
      if (reply.accepted) {
        log.info("request_accepted request={} from=\"{}\" mode={}",
                 safety::to_string(reply.request), who, safety::to_string(reply.mode_after));
      } else {
        log.warn("request_refused request={} from=\"{}\" reason=\"{}\" mode={}",
                 safety::to_string(reply.request), who, safety::to_string(reply.reason),
                 safety::to_string(reply.mode_after));
      }
      if (pending.from_client && link) link->reply(*pending.from_client, reply);
    }
  }

  void report(safety::Mode before, const safety::Outputs& outputs, std::int64_t now_ns) {
    if (outputs.transition) {
      // The last command's sequence lets a reader match the transition to the client's own
      // send log (e.g. "how long after the last command did the safe stop start").
      const std::uint64_t last_sequence = state.last_command ? state.last_command->sequence : 0;
      log.info("transition from={} to={} event={} last_command_sequence={} command_age_ms={:.2f}",
               safety::to_string(before), safety::to_string(state.mode),
               static_cast<int>(outputs.transition->event), last_sequence,
               static_cast<double>(outputs.command_age_ns) / 1e6);
    }
    status.observe(outputs, state);
    if (outputs.feedback_complete && !feedback_complete) {
      // Arm is refused until this line: scripts and tests wait for it instead of guessing.
      log.info("feedback_complete report_messages={}", safety_config.rx.size());
    }
    // Published at once when it changes: clients waiting to arm should not wait a status period.
    const bool feedback_changed = outputs.feedback_complete != feedback_complete;
    feedback_complete = outputs.feedback_complete;
    if (outputs.faults.any()) log.error("faults {}", status.fault_names(outputs.faults));
    if (outputs.rejected) {
      log.warn("command_rejected field={} value={} sequence={}",
               safety::to_string(outputs.rejected->field), outputs.rejected->value,
               outputs.rejected->sequence);
    }
    if (link) {
      link->publish_vehicle_state(status.vehicle_state(decoder->report(), outputs));
      if (now_ns >= next_supervisor_ns || outputs.transition || feedback_changed) {
        link->publish_status(status.supervisor(state, outputs, safety_config.limits,
                                               sensors.snapshot(now_ns, log), now_ns));
        next_supervisor_ns = now_ns + 50'000'000;  // 20 Hz, plus every transition
      }
    }
    if (now_ns >= next_status_ns) {
      const std::string line = status.line(state, outputs, monitor.stats(), bus->counters(),
                                           tx_failures, recorder.active());
      log.info("status {}", line);
      notifier.status(line);
      next_status_ns = now_ns + static_cast<std::int64_t>(config.status_period_s * 1e9);
    }
  }

  // The control thread, and Cyclone's receive threads (which deliver commands and step them on
  // arrival): every thread exists already (all started in the constructor) and the others keep
  // normal scheduling. Cyclone 0.10's XML can set only "recv", not "recvUC", so zeusd finds its
  // receive threads by name.
  void apply_realtime_priority() const {
    if (config.realtime_priority == 0) return;
    sched_param param{};
    param.sched_priority = static_cast<int>(config.realtime_priority);
    const auto refuse = [&](const std::string& thread, int err) {
      return StartupError(fmt::format(
          "{}: key 'control.realtime_priority': value {}: cannot run the {} at SCHED_FIFO {}: {} "
          "(needs CAP_SYS_NICE or RLIMIT_RTPRIO >= {}; 0 = normal scheduling)",
          config.source.string(), config.realtime_priority, thread, config.realtime_priority,
          std::strerror(err), config.realtime_priority));
    };
    if (const int err = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &param); err != 0) {
      throw refuse("control thread", err);
    }
    // Cyclone's threads name themselves once they run: one not yet scheduled still has the
    // creator's name and would be missed (seen under load: recvUC left at normal scheduling).
    const std::string creator = thread_name(::getpid());
    if (!wait_until_named(dds_threads, creator, std::chrono::seconds(2))) {
      spdlog::warn("realtime_priority dds_threads_unnamed_after_s=2 (left at normal scheduling)");
    }
    int receive_threads = 0;
    for (const pid_t tid : dds_threads) {
      const std::string name = thread_name(tid);
      if (name != "recv" && name != "recvUC" && name != "recvMC") continue;
      if (::sched_setscheduler(tid, SCHED_FIFO, &param) != 0) {
        throw refuse("DDS receive thread " + name, errno);
      }
      ++receive_threads;
    }
    spdlog::info("realtime_priority policy=SCHED_FIFO priority={} dds_receive_threads={}",
                 config.realtime_priority, receive_threads);
  }

  int run() {
    apply_realtime_priority();
    const bool on_command = profile.car.tx_timing == vehicle::TxTiming::kOnCommand && link;
    scheduler.emplace(config.control_period_ns(), on_command, monotonic_now_ns());
    step_timer.arm_at(scheduler->deadline_ns());
    const auto locked = [this](void (Impl::*handler)()) {
      return
          [this, handler](std::uint32_t) { locked_run([this, handler] { (this->*handler)(); }); };
    };
    loop.add(step_timer.fd(), EPOLLIN, locked(&Impl::on_step_timer));
    loop.add(watchdog_timer.fd(), EPOLLIN, locked(&Impl::on_watchdog));
    loop.add(signals.fd(), EPOLLIN, locked(&Impl::on_signal));
    // Frames are drained as they arrive so the bus queue never backs up between ticks; they
    // are processed at the next tick, in order.
    loop.add(bus->fd(), EPOLLIN, locked(&Impl::drain_bus));
    if (local_stop) loop.add(local_stop->fd(), EPOLLIN, locked(&Impl::on_local_accept));
    spdlog::info(
        "started profile={} dbc={} bus={} rate_hz={} tx_timing={} link={} domain={} participant={} "
        "stop_socket={} drivers={} watchdog_s={}",
        profile.car.name, profile.car.dbc_path.string(), config.bus_uri, config.control_rate_hz,
        on_command ? "on_command" : "periodic", config.link.enabled, config.link.domain_id,
        link ? link->participant_id() : std::string("none"),
        local_stop ? local_stop->path().string() : std::string("none"), sensors.size(),
        static_cast<double>(notifier.watchdog_interval_ns()) / 1e9);
    notifier.ready(fmt::format("running: profile {} on {}", profile.car.name, config.bus_uri));
    {
      std::lock_guard lock(step_mutex);
      running = true;
    }
    while (!exit_now) loop.run_once(100);
    StepLog::Batch said;
    {
      std::lock_guard lock(step_mutex);
      running = false;
      said = log.take();
    }
    StepLog::emit(said);
    sensors.stop();
    recorder.stop();
    return exit_code;
  }
};

Daemon::Daemon(DaemonConfig config, RunOptions options)
    : impl_(std::make_unique<Impl>(std::move(config), std::move(options))) {}

Daemon::~Daemon() = default;

int Daemon::run() {
  return impl_->run();
}

}  // namespace zeus::daemon
