#include "zeus/daemon/daemon.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/epoll.h>

#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "zeus/can/open_bus.hpp"
#include "zeus/daemon/bus_port.hpp"
#include "zeus/daemon/bus_recorder.hpp"
#include "zeus/daemon/control_loop.hpp"
#include "zeus/daemon/event_loop.hpp"
#include "zeus/daemon/local_stop_server.hpp"
#include "zeus/daemon/process_threads.hpp"
#include "zeus/daemon/realtime.hpp"
#include "zeus/daemon/sensor_hub.hpp"
#include "zeus/daemon/shutdown_sequencer.hpp"
#include "zeus/daemon/step_log.hpp"
#include "zeus/daemon/systemd_notifier.hpp"
#include "zeus/daemon/transforms_config.hpp"
#include "zeus/hal/clock.hpp"
#include "zeus/hal/priority_mutex.hpp"
#include "zeus/interface/local_stop.hpp"
#include "zeus/interface/recorder.hpp"
#include "zeus/interface/topics.hpp"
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
  options.dbc_how = fmt::format("give it with zeusd --dbc FILE or the key 'vehicle.dbc' in {}",
                                config.source.string());
  auto profile = vehicle_adapter::load_profile(config.profile, options);
  if (!profile) {
    throw StartupError(fmt::format("{}: key 'vehicle.profile': cannot load '{}': {}",
                                   config.source.string(), config.profile.string(),
                                   profile.error_message()));
  }
  return std::move(profile).value();
}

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

}  // namespace

// The wiring: builds every part from the config (each failure a StartupError naming the file
// and key), connects the loop's fds and the link's arrivals to the ControlLoop under one step
// mutex, handles signals and the local stop socket, and shuts down.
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
  BusRecorder recorder;
  std::optional<BusPort> bus;
  // One step at a time: the loop's handlers and a command arriving on Cyclone's thread (which
  // steps right there, saving a thread wake-up) take it. Declared before `link`, whose
  // destructor waits for a running callback.
  hal::PriorityMutex step_mutex;
  bool running = false;  // under step_mutex: arrivals are ignored before run() and after it
  std::unique_ptr<link::DaemonLink> link;
  std::set<pid_t> dds_threads;  // started by Cyclone while the link was opened
  SensorHub sensors;
  EventLoop loop;
  SystemdNotifier notifier;
  ShutdownSequencer shutdown;
  std::optional<LocalStopServer> local_stop;
  StepLog log;  // what a step (or any handler holding step_mutex) says, emitted after it
  std::optional<ControlLoop> control;
  // The MCAP recording (--record-mcap): its own participant on zeusd's domain, and the bus.
  std::unique_ptr<interface::Recorder> mcap;

  Impl(DaemonConfig cfg, RunOptions opts)
      : config(std::move(cfg)),
        options(std::move(opts)),
        profile(load_vehicle(config)),
        recorder("can"),
        shutdown(static_cast<std::int64_t>(config.shutdown_timeout_s * 1e9)) {
    build_safety_config();
    open_bus();
    if (config.link.enabled) open_link();
    if (!config.link.enabled && !config.transforms.empty())
      log.warn("tf_static_not_published count={} reason=\"link.enabled is false\"",
               config.transforms.size());
    warn_frame_mismatches();
    open_local_stop();
    start_drivers();
    const auto record = options.record_path.empty() ? config.recording.path : options.record_path;
    if (!record.empty()) start_recording(record);
    if (!options.record_mcap_dir.empty()) start_mcap();
    control.emplace(ControlLoop::Parts{config, safety_config, *bus, recorder, sensors, link.get(),
                                       local_stop ? &*local_stop : nullptr, shutdown, notifier,
                                       log});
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
    safety_config = profile.core_config(config.control_period_ns());
    for (const auto& driver : config.drivers) {
      safety_config.limits.health_rules.push_back({driver.name, driver.reaction});
    }
    safety_config.encoder = &*encoder;
    safety_config.decoder = &*command_decoder;
    if (const auto valid = safety::validate(safety_config); !valid) {
      throw StartupError(fmt::format("{}: profile '{}' is not usable by the safety core: {}",
                                     config.source.string(), profile.car.yaml_path.string(),
                                     valid.error_message()));
    }
  }

  void open_bus() {
    // Every frame, no filters: frames with our own TX ids must be seen (another sender), and
    // neither backend delivers a node's own frames. Error frames come back too, so a
    // controller state that changes twice between two receives is still seen.
    can::BusOptions bus_options;
    bus_options.deliver_error_frames = true;
    try {
      auto opened = can::open_bus(config.bus_uri, bus_options);
      recorder.set_interface(opened->name());  // "vcan0", "bench": what candump would print
      bus.emplace(std::move(opened), safety_config.tx_whitelist, *decoder, recorder);
    } catch (const std::exception& e) {
      throw StartupError(fmt::format("{}: key 'can.bus': {}", config.source.string(), e.what()));
    }
  }

  void open_link() {
    if (config.link.identity.empty() && !config.link.unsecured_anyone_may_command) {
      throw StartupError(fmt::format(
          "{}: key 'link.identity': missing: without a DDS Security identity any process that "
          "reaches DDS domain {} can arm and drive the car; issue one (zeusctl keys issue NAME "
          "--role zeusd --ca KEYS) or accept that risk with link.unsecured_anyone_may_command: "
          "true",
          config.source.string(), config.link.domain_id));
    }
    link::LinkConfig link_config;
    link_config.dds.domain_id = config.link.domain_id;
    link_config.dds.identity = config.link.identity.string();
    link_config.authority.max_command_age_ns =
        static_cast<std::int64_t>(config.link.max_command_age_s * 1e9);
    link_config.adapter.wheelbase_m = profile.limits.wheelbase_m;
    link_config.adapter.steer_ratio = profile.limits.steer_ratio;
    link_config.adapter.full_brake_decel_mps2 = profile.limits.brake_decel_max_mps2;
    link_config.adapter.vehicle_profile = profile.car.name;
    link_config.adapter.gear_by_wire =
        profile.car.commands_quantity(vehicle::CommandQuantity::kGear);
    const auto threads_before = process_thread_ids();
    try {
      link = std::make_unique<link::DaemonLink>(link_config);
    } catch (const std::exception& e) {
      throw StartupError(fmt::format("DDS link (domain {}): {}", config.link.domain_id, e.what()));
    }
    // Only Cyclone starts threads while the participant is created (the drivers start later).
    dds_threads = threads_started_since(threads_before);
    // A fresh command or a request may step at once (the scheduler decides); events
    // (rejections, liveliness) wait for the next step, so a rejected client sending fast
    // cannot make zeusd step faster.
    link->set_input_callback([this](link::DaemonLink::Input what) {
      if (what != link::DaemonLink::Input::kEvent) on_link_input();
    });
    publish_static_transforms();
  }

  // Once, stamped now: the writer keeps the message for every client that joins later.
  void publish_static_transforms() {
    if (config.transforms.empty()) return;
    std::string frames;
    for (const auto& t : config.transforms) {
      frames += (frames.empty() ? "" : ",") + t.parent + "->" + t.child;
    }
    if (!link->publish_static_transforms(config.transforms, hal::realtime_ns())) {
      throw StartupError(fmt::format("{}: key 'transforms': publishing {} on {} failed",
                                     config.source.string(), frames, interface::topics::kTfStatic));
    }
    log.info("tf_static_published count={} frames={}", config.transforms.size(), frames);
  }

  // A driver's frame no transform names, or a leaf frame no driver stamps: most often a
  // misspelt frame name, which the tree itself cannot tell.
  void warn_frame_mismatches() {
    std::vector<std::string> frames;
    for (const auto& driver : config.drivers) frames.push_back(driver.frame_id);
    const FrameMismatches m = frame_mismatches(config.transforms, frames);
    for (const auto& frame : m.unplaced) {
      log.warn("tf_frame_unplaced frame={} reason=\"a driver stamps it, no transform names it\"",
               frame);
    }
    for (const auto& frame : m.unpublished) {
      log.warn(
          "tf_frame_without_driver frame={} reason=\"a leaf of the transforms no driver "
          "stamps\"",
          frame);
    }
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

  void start_recording(const std::filesystem::path& path) {
    try {
      recorder.start(path);
      log.info("recording_started path={}", path.string());
    } catch (const std::exception& e) {
      log.error("recording_failed {}", e.what());
    }
  }

  // ---- handlers (each under the step mutex) -------------------------------------------------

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

  // A command or request arrived (on Cyclone's receive thread): the control loop may step
  // right here.
  void on_link_input() {
    StepLog::Batch said;
    {
      std::lock_guard lock(step_mutex);
      if (!running) return;
      control->on_arrival();
      said = log.take();
    }
    StepLog::emit(said);  // after the step, outside the mutex
  }

  void on_local_accept() {
    for (const int fd : local_stop->accept_connections()) {
      loop.add(fd, EPOLLIN,
               [this, fd](std::uint32_t) { locked_run([this, fd] { on_local_readable(fd); }); });
    }
  }

  // A request on the local socket: "id" is answered at once; a stop (or reset) is a request
  // for the core like a DDS one, answered after the step that decides it.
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
                         interface::local_reply_line(false, safety::to_string(control->mode()),
                                                     "zeusd is shutting down"));
      return;
    }
    control->on_local_request(*core_request, *request);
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

  void start_mcap() {
    interface::RecorderConfig rc;
    rc.dir = options.record_mcap_dir;
    rc.prefix = "zeusd";
    rc.dds.domain_id = config.link.domain_id;
    // A secured zeusd records with its own identity: an unsecured participant would see
    // none of the secured topics and would be an unauthenticated participant on the domain.
    rc.dds.identity = config.link.identity.string();
    // zstd, as zeus-record: the control thread only queues its CAN frames (record_can_frame);
    // the recorder's own thread encodes, compresses and writes them.
    try {
      mcap = std::make_unique<interface::Recorder>(rc);
    } catch (const std::exception& e) {
      throw StartupError(fmt::format("--record-mcap {}: {}", rc.dir.string(), e.what()));
    }
    recorder.set_mcap(mcap.get());
    log.info("mcap_recording dir={} security={}", rc.dir.string(),
             rc.dds.identity.empty() ? "none" : "identity:" + rc.dds.identity);
  }

  void toggle_recording() {
    if (recorder.active()) {
      log.info("recording_stopped path={} frames={}", recorder.path().string(), recorder.frames());
      recorder.stop();
    } else {
      start_recording(
          BusRecorder::timestamped_path(config.recording.directory, hal::realtime_ns()));
    }
  }

  void begin_shutdown(int signo) {
    const safety::Mode mode = control->mode();
    const bool first = !shutdown.stopping();
    const auto request = shutdown.begin(mode, hal::monotonic_ns());
    if (!first) {
      log.warn("shutdown_pending signal={} mode={} reason=\"still bringing the car to a stop\"",
               strsignal(signo), safety::to_string(mode));
      return;
    }
    log.info("shutdown_requested signal={} mode={}", strsignal(signo), safety::to_string(mode));
    notifier.stopping(fmt::format("stopping (mode {})", safety::to_string(mode)));
    if (request) control->inject(*request, "shutdown");
  }

  // ---- run ----------------------------------------------------------------------------------

  int run() {
    apply_realtime_priority(config, dds_threads);  // every thread exists by now
    const bool on_command = profile.car.tx_timing == vehicle::TxTiming::kOnCommand && link;
    control->start(on_command, hal::monotonic_ns());
    const auto locked = [this](std::function<void()> handler) {
      return [this, handler = std::move(handler)](std::uint32_t) { locked_run(handler); };
    };
    loop.add(control->step_timer_fd(), EPOLLIN, locked([this] { control->on_step_timer(); }));
    loop.add(control->watchdog_timer_fd(), EPOLLIN,
             locked([this] { control->on_watchdog_timer(); }));
    loop.add(signals.fd(), EPOLLIN, locked([this] { on_signal(); }));
    // Frames are drained as they arrive so the bus queue never backs up between ticks; they
    // are processed at the next tick, in order.
    loop.add(bus->fd(), EPOLLIN, locked([this] { bus->drain(); }));
    if (local_stop) loop.add(local_stop->fd(), EPOLLIN, locked([this] { on_local_accept(); }));
    spdlog::info(
        "started profile={} dbc={} bus={} rate_hz={} tx_timing={} link={} domain={} participant={} "
        "security={} stop_socket={} drivers={} watchdog_s={}",
        profile.car.name, profile.car.dbc_path.string(), config.bus_uri, config.control_rate_hz,
        on_command ? "on_command" : "periodic", config.link.enabled, config.link.domain_id,
        link ? link->participant_id() : std::string("none"),
        !config.link.enabled           ? std::string("none")
        : config.link.identity.empty() ? std::string("OFF(unsecured_anyone_may_command)")
                                       : "identity:" + config.link.identity.string(),
        local_stop ? local_stop->path().string() : std::string("none"), sensors.size(),
        static_cast<double>(notifier.watchdog_interval_ns()) / 1e9);
    notifier.ready(fmt::format("running: profile {} on {}", profile.car.name, config.bus_uri));
    {
      std::lock_guard lock(step_mutex);
      running = true;
    }
    while (!control->finished()) loop.run_once(100);
    StepLog::Batch said;
    {
      std::lock_guard lock(step_mutex);
      running = false;
      said = log.take();
    }
    StepLog::emit(said);
    sensors.stop();
    recorder.stop();
    if (mcap) {
      recorder.set_mcap(nullptr);
      mcap->stop();
      const auto stats = mcap->stats();
      std::string topics;
      for (const auto& [topic, count] : stats.per_topic)
        topics += fmt::format("{}{}:{}", topics.empty() ? "" : ",", topic, count);
      spdlog::info("mcap_recording_stopped messages={} files={} topics={}", stats.messages,
                   stats.files.size(), topics.empty() ? "none" : topics);
    }
    return control->exit_code();
  }
};

Daemon::Daemon(DaemonConfig config, RunOptions options)
    : impl_(std::make_unique<Impl>(std::move(config), std::move(options))) {}

Daemon::~Daemon() = default;

int Daemon::run() {
  return impl_->run();
}

}  // namespace zeus::daemon
