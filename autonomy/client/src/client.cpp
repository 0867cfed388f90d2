#include "zeus/client/client.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <unordered_map>

#include "zeus/hal/clock.hpp"
#include "zeus/hal/priority_mutex.hpp"
#include "zeus/interface/endpoint.hpp"
#include "zeus/interface/keys.hpp"
#include "zeus/interface/local_stop.hpp"
#include "zeus/interface/names.hpp"
#include "zeus/interface/security.hpp"
#include "zeus/interface/text.hpp"
#include "zeus/interface/time.hpp"
#include "zeus/interface/topics.hpp"
#include "zeus/link/wire_codes.hpp"

namespace zeus::client {

namespace itf = zeus::interface;

namespace {

constexpr auto kRequestRetry = std::chrono::milliseconds(200);
constexpr auto kSocketTimeout = std::chrono::milliseconds(300);
constexpr std::size_t kMaxWarnings = 64;
// zeusd publishes its status at 20 Hz: this long without one, another supervisor's counts.
constexpr auto kSupervisorSilence = std::chrono::milliseconds(1000);
constexpr std::size_t kMaxForeign = 256;
constexpr std::size_t kMaxKnownWriters = 4096;

using itf::text_of;

VehicleState from_wire(const itf::VehicleState& w) {
  VehicleState s;
  s.stamp_ns = itf::to_ns(w.header.stamp);
  s.speed_mps = w.speed_mps;
  s.steer_rad = w.steer_rad;
  s.steer_rate_radps = w.steer_rate_radps;
  s.gear = link::gear_from_wire(w.gear).value_or(Gear::kNone);
  s.throttle_fraction = w.throttle_fraction;
  s.brake_fraction = w.brake_fraction;
  for (int i = 0; i < 4; ++i) s.wheel_speed_mps[i] = w.wheel_speed_mps[i];
  s.bywire_enabled = w.bywire_enabled;
  s.bywire_fault = w.bywire_fault;
  s.driver_override = w.driver_override;
  return s;
}

Status from_wire(const itf::SupervisorStatus& w, Mode mode) {
  Status s;
  s.stamp_ns = itf::to_ns(w.header.stamp);
  s.mode = mode;
  for (std::uint32_t i = 0; i < w.faults._length; ++i) {
    s.faults.push_back(text_of(w.faults._buffer[i]));
  }
  s.feedback_complete = w.feedback_complete;
  s.commander_id = text_of(w.commander_id);
  s.commander_name = text_of(w.commander_name);
  s.commander_subject = text_of(w.commander_subject);
  s.commands_accepted = w.commands_accepted;
  s.rejected_not_commander = w.rejected_not_commander;
  s.rejected_stale = w.rejected_stale;
  s.rejected_replayed = w.rejected_replayed;
  s.rejected_future = w.rejected_future;
  s.rejected_invalid = w.rejected_invalid;
  s.liveliness_lost = w.liveliness_lost;
  s.deadline_missed = w.deadline_missed;
  s.last_rejection = text_of(w.last_rejection);
  s.clamp_events = w.clamp_events;
  s.command_age_s = w.command_age_s;
  s.command_timeout_s = w.command_timeout_s;
  s.capabilities.vehicle_profile = text_of(w.vehicle_profile);
  s.capabilities.gear_by_wire = w.gear_by_wire;
  s.capabilities.curvature_steering = w.curvature_steering;
  s.capabilities.torque_longitudinal = w.torque_longitudinal;
  for (std::uint32_t i = 0; i < w.sensors._length; ++i) {
    const auto& x = w.sensors._buffer[i];
    s.sensors.push_back(SensorStatus{text_of(x.name), text_of(x.status), x.expected_rate_hz,
                                     x.measured_rate_hz, x.age_s, x.errors, x.drops});
  }
  return s;
}

// Secured: a client's inbound writers go in the one partition its permissions allow
// (zeus.id.<its identity name>), from which zeusd reads who it is.
itf::QosPtr in_partition(itf::QosPtr qos, const std::string& identity_name) {
  if (!identity_name.empty()) {
    dds_qset_partition1(qos.get(), itf::keys::partition_of(identity_name).c_str());
  }
  return qos;
}

}  // namespace

struct Client::Impl {
  ClientConfig config;
  std::string identity_name;  // "" = unsecured
  itf::Entity participant;
  std::string self_id;
  std::string write_refusal;  // why this identity has no command writers ("" = it has them)
  std::atomic<std::uint64_t> sequence{0};
  std::atomic<std::uint64_t> request_id{0};

  // Priority-inheriting: a user's control thread at SCHED_FIFO reads the latest state under it
  // while Cyclone's listener threads, normally scheduled, write it.
  mutable hal::PriorityMutex mutex;
  std::condition_variable_any reply_arrived;
  std::condition_variable_any status_arrived;
  std::map<std::uint64_t, Reply> replies;  // by request id, until the caller collects
  std::optional<VehicleState> latest_state;
  std::optional<Status> latest_status;
  std::function<void(const VehicleState&)> state_callback;
  std::function<void(const Status&)> status_callback;

  // The supervisor (see ClientConfig::supervisor_id) and everyone else.
  std::string supervisor;         // GUID, "" until bound
  std::string supervisor_source;  // how it was chosen
  bool pinned = false;            // by supervisor_id or the local socket: never rebound
  dds_instance_handle_t supervisor_status_writer = 0;
  std::chrono::steady_clock::time_point supervisor_heard{};              // its newest status
  std::map<std::pair<std::string, std::string>, std::uint64_t> foreign;  // (GUID, topic) -> n
  std::deque<std::string> warnings;
  std::optional<std::uint8_t> unknown_mode;  // the last unknown mode code warned about
  std::unordered_map<dds_instance_handle_t, std::string> writer_owner;

  // The lease, as zeusd reports it.
  bool lease_held = false;
  std::int64_t lease_since_ns = 0;  // zeusd's stamp of the reply that granted it
  std::optional<std::string> lease_loss;
  std::function<void(const std::string&)> lease_lost_callback;

  std::unique_ptr<itf::Writer<itf::Command>> command_writer;
  std::unique_ptr<itf::Writer<itf::Request>> request_writer;
  std::unique_ptr<itf::Writer<itf::Heartbeat>> heartbeat_writer;
  std::unique_ptr<itf::Reader<itf::Reply>> reply_reader;
  std::unique_ptr<itf::Reader<itf::VehicleState>> state_reader;
  std::unique_ptr<itf::Reader<itf::SupervisorStatus>> status_reader;
  // rt/tf_static by writer's participant: it may come before the supervisor is bound; only the
  // supervisor's is used (a ROS 2 static broadcaster on the domain is not zeusd).
  std::map<std::string, itf::TransformTree> transforms_by_owner;
  std::condition_variable_any transforms_arrived;
  std::unique_ptr<itf::Reader<itf::TFMessage>> tf_reader;
  std::jthread heartbeat_thread;  // last: stopped and joined first

  explicit Impl(ClientConfig c)
      : config(std::move(c)),
        identity_name(config.dds.identity.empty() ? std::string()
                                                  : itf::check_identity(config.dds.identity).name),
        participant(itf::create_participant(config.dds)) {
    dds_guid_t guid{};
    dds_get_guid(participant.get(), &guid);
    self_id = itf::to_string(guid);
    choose_pinned_supervisor();
    const dds_entity_t p = participant.get();
    const auto rr_q = itf::request_reply_qos();
    const auto state_q = itf::state_qos();
    make_writers(p);
    reply_reader = std::make_unique<itf::Reader<itf::Reply>>(
        p, itf::topics::kReply, rr_q.get(), itf::ReaderEvents{[this] { on_replies(); }, {}, {}});
    state_reader = std::make_unique<itf::Reader<itf::VehicleState>>(
        p, itf::topics::kVehicleState, state_q.get(),
        itf::ReaderEvents{[this] { on_state(); }, {}, {}});
    status_reader = std::make_unique<itf::Reader<itf::SupervisorStatus>>(
        p, itf::topics::kSupervisorStatus, state_q.get(),
        itf::ReaderEvents{[this] { on_status(); }, {}, {}});
    const auto tf_q = itf::static_transform_qos();
    tf_reader = std::make_unique<itf::Reader<itf::TFMessage>>(
        p, itf::topics::kTfStatic, tf_q.get(),
        itf::ReaderEvents{[this] { on_transforms(); }, {}, {}});
    for (itf::ReaderBase* r : {static_cast<itf::ReaderBase*>(reply_reader.get()),
                               static_cast<itf::ReaderBase*>(state_reader.get()),
                               static_cast<itf::ReaderBase*>(status_reader.get()),
                               static_cast<itf::ReaderBase*>(tf_reader.get())}) {
      r->start();
    }
    if (heartbeat_writer) {
      heartbeat_thread =
          std::jthread([this](const std::stop_token& stop) { heartbeat_loop(stop); });
    }
  }

  // An identity whose permissions grant no command writer (an observer) still reads: the
  // writers stay absent and every command or request says why.
  void make_writers(dds_entity_t p) {
    const auto cmd_q = in_partition(itf::command_writer_qos(config.timing), identity_name);
    const auto hb_q = in_partition(itf::heartbeat_writer_qos(config.timing), identity_name);
    const auto rq_q = in_partition(itf::request_reply_qos(), identity_name);
    try {
      command_writer =
          std::make_unique<itf::Writer<itf::Command>>(p, itf::topics::kCommand, cmd_q.get());
      request_writer =
          std::make_unique<itf::Writer<itf::Request>>(p, itf::topics::kRequest, rq_q.get());
      heartbeat_writer =
          std::make_unique<itf::Writer<itf::Heartbeat>>(p, itf::topics::kHeartbeat, hb_q.get());
    } catch (const itf::DdsError& e) {
      if (e.code() != DDS_RETCODE_NOT_ALLOWED_BY_SECURITY) throw;
      command_writer.reset();
      request_writer.reset();
      heartbeat_writer.reset();
      write_refusal = "identity '" + identity_name +
                      "' may not command: its permissions grant no writer on " +
                      itf::topics::kCommand + " (an observer identity only reads)";
    }
  }

  // Rules 1 and 2 of ClientConfig::supervisor_id (before any reader exists).
  void choose_pinned_supervisor() {
    if (!config.supervisor_id.empty()) {
      supervisor = config.supervisor_id;
      supervisor_source = "supervisor_id";
      pinned = true;
      return;
    }
    if (config.supervisor_socket.empty()) return;
    const std::filesystem::path path = config.supervisor_socket == "auto"
                                           ? itf::default_stop_socket(config.dds.domain_id)
                                           : std::filesystem::path(config.supervisor_socket);
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) return;  // no zeusd on this machine (or elsewhere)
    const auto reply = itf::local_request(path, itf::LocalVerb::kId, kSocketTimeout);
    if (reply.answered && !reply.id.empty()) {
      supervisor = reply.id;
      supervisor_source = "local socket " + path.string();
      pinned = true;
    } else {
      warn("zeusd's local socket " + path.string() + " did not name zeusd (" + reply.error +
           "): taking the first supervisor status seen");
    }
  }

  // Caller holds the mutex.
  void warn(std::string text) {
    if (warnings.size() >= kMaxWarnings) warnings.pop_front();
    warnings.push_back(std::move(text));
  }

  // Caller holds the mutex. The supervisor's mode code, if this client knows it; else warns
  // (once per code in a row: a status comes many times a second).
  std::optional<Mode> mode_of(std::uint8_t code, const char* topic) {
    const auto mode = link::mode_from_wire(code);
    if (mode) {
      unknown_mode.reset();
    } else if (unknown_mode != code) {
      unknown_mode = code;
      warn("zeusd's " + std::string(topic) + " carries mode code " + std::to_string(code) +
           ", which this client does not know (is zeusd of another version?)");
    }
    return mode;
  }

  // The participant behind a writer, from DDS discovery (never from the sample).
  std::string owner_of(dds_entity_t reader, dds_instance_handle_t publication) {
    {
      std::lock_guard lock(mutex);
      if (const auto it = writer_owner.find(publication); it != writer_owner.end()) {
        return it->second;
      }
    }
    dds_builtintopic_endpoint_t* e = dds_get_matched_publication_data(reader, publication);
    if (e == nullptr) return {};
    std::string id = itf::to_string(e->participant_key);
    dds_builtintopic_free_endpoint(e);
    std::lock_guard lock(mutex);
    if (writer_owner.size() >= kMaxKnownWriters) writer_owner.clear();
    writer_owner.emplace(publication, id);
    return id;
  }

  // Caller holds the mutex. The entry of another participant writing `topic`, reported once
  // when first seen (nullptr when too many are tracked).
  std::uint64_t* note_foreign(const std::string& owner, const std::string& topic) {
    const auto key = std::make_pair(owner, topic);
    auto it = foreign.find(key);
    if (it == foreign.end()) {
      if (foreign.size() >= kMaxForeign) return nullptr;
      it = foreign.emplace(key, 0).first;
      warn("another participant " + owner + " writes " + topic + ": ignored (the supervisor is " +
           supervisor + ", " + supervisor_source + ")");
    }
    return &it->second;
  }

  // Caller holds the mutex. True if `owner` is the supervisor; else counts and reports it.
  bool from_supervisor(const std::string& owner, const char* topic) {
    if (!supervisor.empty() && owner == supervisor) return true;
    if (supervisor.empty() || owner.empty()) return false;  // not bound yet: nothing to say
    if (std::uint64_t* n = note_foreign(owner, topic)) ++*n;
    return false;
  }

  // Caller holds the mutex. A supervisor status from `owner` stamped with `frame_id`: binds
  // (rule 3) or rebinds when the bound one's status writer is gone or has been silent for
  // kSupervisorSilence (a killed zeusd stays matched until its participant lease runs out,
  // 10 s by default). Another supervisor while this client holds a lease means that lease is
  // gone (a restarted zeusd granted none): returns the lease-lost call, so the client is told
  // why its commands are refused instead of streaming into rejections.
  std::function<void()> consider_supervisor(const std::string& owner, const std::string& frame_id,
                                            dds_instance_handle_t writer) {
    const auto now = std::chrono::steady_clock::now();
    if (!owner.empty() && owner == supervisor) {
      supervisor_heard = now;
      return {};
    }
    if (owner.empty() || owner != frame_id) return {};
    if (supervisor.empty()) {
      if (pinned) return {};
      supervisor = owner;
      supervisor_source = "first status seen";
      supervisor_status_writer = writer;
      supervisor_heard = now;
      return {};
    }
    const bool silent = now - supervisor_heard > kSupervisorSilence;
    dds_builtintopic_endpoint_t* e =
        dds_get_matched_publication_data(status_reader->handle(), supervisor_status_writer);
    const bool matched = e != nullptr;
    if (e != nullptr) dds_builtintopic_free_endpoint(e);
    if (matched && !silent) return {};  // the bound supervisor is still there
    const std::string old = supervisor;
    const std::string lost = "the supervisor " + old + (matched ? " has been silent" : " is gone") +
                             " and " + owner +
                             " now publishes a supervisor status (zeusd restarted?); it granted "
                             "this client no lease, so commands are refused until it arms again";
    if (pinned) return lose_lease(lost);  // pinned stays pinned; the lease is gone all the same
    warn("the supervisor " + old + (matched ? " has been silent" : " is gone") + "; now bound to " +
         owner);
    supervisor = owner;
    supervisor_status_writer = writer;
    supervisor_heard = now;
    foreign.erase(std::make_pair(owner, std::string(itf::topics::kSupervisorStatus)));
    return lose_lease(lost);
  }

  // Caller holds the mutex; returns what to call (outside it) if the lease was lost.
  std::function<void()> lose_lease(const std::string& why) {
    if (!lease_held) return {};
    lease_held = false;
    lease_loss = why;
    warn("lease lost: " + why);
    if (!lease_lost_callback) return {};
    return [cb = lease_lost_callback, why] { cb(why); };
  }

  // Each write asserts the participant's liveliness (MANUAL_BY_PARTICIPANT), so this one loop
  // keeps every writer of this client alive.
  void heartbeat_loop(const std::stop_token& stop) {
    std::mutex m;
    std::condition_variable_any cv;
    std::uint64_t n = 0;
    std::unique_lock lock(m);
    while (!stop.stop_requested()) {
      itf::Heartbeat hb{};
      hb.header.stamp = itf::to_time(hal::realtime_ns());
      itf::set_text(hb.header.frame_id, self_id);
      itf::set_text(hb.commander_name, config.name);
      hb.sequence_number = ++n;
      heartbeat_writer->write(hb);
      cv.wait_for(lock, stop, config.heartbeat_period, [] { return false; });
    }
  }

  void on_replies() {
    bool any = false;
    reply_reader->take([&](const itf::Reply& r, const dds_sample_info_t& info) {
      if (text_of(r.client_id) != self_id) return;  // someone else's
      const std::string owner = owner_of(reply_reader->handle(), info.publication_handle);
      std::lock_guard lock(mutex);
      if (!from_supervisor(owner, itf::topics::kReply)) return;
      replies[r.request_id] =
          Reply{r.accepted, false, text_of(r.reason), mode_of(r.mode, itf::topics::kReply),
                itf::to_ns(r.header.stamp)};
      any = true;
    });
    if (any) reply_arrived.notify_all();
  }

  void on_state() {
    state_reader->take([&](const itf::VehicleState& w, const dds_sample_info_t& info) {
      const std::string owner = owner_of(state_reader->handle(), info.publication_handle);
      const VehicleState s = from_wire(w);
      std::function<void(const VehicleState&)> cb;
      {
        std::lock_guard lock(mutex);
        if (!from_supervisor(owner, itf::topics::kVehicleState)) return;
        latest_state = s;
        cb = state_callback;
      }
      if (cb) cb(s);
    });
  }

  void on_transforms() {
    constexpr std::size_t kMaxOwners = 16;
    tf_reader->take([&](const itf::TFMessage& m, const dds_sample_info_t& info) {
      const std::string owner = owner_of(tf_reader->handle(), info.publication_handle);
      if (owner.empty()) return;
      std::optional<itf::TransformTree> tree;
      std::string problem;
      try {
        tree.emplace(itf::from_wire(m));
      } catch (const std::invalid_argument& e) {
        problem = e.what();
      }
      std::lock_guard lock(mutex);
      if (!tree) {
        if (owner == supervisor) {
          warn("zeusd's " + std::string(itf::topics::kTfStatic) +
               " is not a tree of frames, ignored: " + printable(problem, 200));
        }
        return;
      }
      if (transforms_by_owner.size() >= kMaxOwners && !transforms_by_owner.contains(owner)) {
        std::erase_if(transforms_by_owner, [&](const auto& e) { return e.first != supervisor; });
      }
      transforms_by_owner[owner] = std::move(*tree);
    });
    transforms_arrived.notify_all();
  }

  // Caller holds the mutex.
  const itf::TransformTree* supervisor_transforms() const {
    if (supervisor.empty()) return nullptr;
    const auto it = transforms_by_owner.find(supervisor);
    return it == transforms_by_owner.end() ? nullptr : &it->second;
  }

  void on_status() {
    status_reader->take([&](const itf::SupervisorStatus& w, const dds_sample_info_t& info) {
      const std::string owner = owner_of(status_reader->handle(), info.publication_handle);
      Status s;
      std::function<void(const Status&)> cb;
      std::function<void()> lost;
      {
        std::lock_guard lock(mutex);
        lost = consider_supervisor(owner, text_of(w.header.frame_id), info.publication_handle);
        const auto mode = from_supervisor(owner, itf::topics::kSupervisorStatus)
                              ? mode_of(w.mode, itf::topics::kSupervisorStatus)
                              : std::nullopt;
        if (mode) {
          s = from_wire(w, *mode);
          latest_status = s;
          cb = status_callback;
        }
        // A status made after zeusd granted the lease that names another commander, or none.
        if (mode && lease_held && s.stamp_ns > lease_since_ns && s.commander_id != self_id) {
          lost = lose_lease(s.commander_id.empty()
                                ? std::string("zeusd's status shows no commander")
                                : "zeusd's status shows " + printable(s.commander_name, 64) + " (" +
                                      s.commander_id + ") as the commander");
        }
      }
      status_arrived.notify_all();
      transforms_arrived.notify_all();  // the supervisor may just have been bound
      if (cb) cb(s);
      if (lost) lost();
    });
  }

  static std::string printable(const std::string& text, std::size_t max) {
    return itf::printable(text, max);
  }

  // A request's answer, for the lease: arm/engage accepted = held; disarm accepted =
  // released; refused because another or nobody holds it = lost.
  void track_lease(Request kind, const Reply& reply) {
    std::function<void()> lost;
    {
      std::lock_guard lock(mutex);
      if (reply.accepted && (kind == Request::kArm || kind == Request::kEngage)) {
        lease_held = true;
        lease_since_ns = reply.stamp_ns;
        lease_loss.reset();
      } else if (reply.accepted && kind == Request::kDisarm) {
        lease_held = false;
      } else if (!reply.accepted && reply.reason.find("holds the lease") != std::string::npos) {
        lost = lose_lease("zeusd refused " + std::string(safety::to_string(kind)) + ": " +
                          reply.reason);
      }
    }
    if (lost) lost();
  }
};

Client::Client(ClientConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {}
Client::~Client() = default;

bool Client::wait_for_daemon(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    bool bound = false;
    {
      std::lock_guard lock(impl_->mutex);
      bound = !impl_->supervisor.empty() && impl_->latest_status.has_value();
    }
    if (bound && !impl_->command_writer) return true;  // an observer only reads
    if (bound && impl_->command_writer->matched_readers() > 0 &&
        impl_->request_writer->matched_readers() > 0 &&
        impl_->reply_reader->matched_writers() > 0) {
      return true;
    }
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

bool Client::wait_for_vehicle(std::chrono::milliseconds timeout) {
  std::unique_lock lock(impl_->mutex);
  return impl_->status_arrived.wait_for(lock, timeout, [&] {
    return impl_->latest_status && impl_->latest_status->feedback_complete;
  });
}

Reply Client::request(Request kind) {
  if (!impl_->request_writer) return Reply{false, false, impl_->write_refusal, {}, 0};
  const std::uint64_t id = ++impl_->request_id;
  itf::Request r{};
  r.header.stamp = itf::to_time(hal::realtime_ns());
  itf::set_text(r.header.frame_id, impl_->self_id);
  itf::set_text(r.commander_name, impl_->config.name);
  r.request_id = id;
  r.kind = link::to_wire(kind);
  // Resent (same id) until answered: right after discovery the daemon may not have matched
  // our reply reader yet; it decides each id once and repeats its answer.
  const auto deadline = std::chrono::steady_clock::now() + impl_->config.reply_timeout;
  std::unique_lock lock(impl_->mutex);
  for (;;) {
    lock.unlock();
    const bool written = impl_->request_writer->write(r);
    lock.lock();
    if (!written) return Reply{false, false, "request could not be sent", {}, 0};
    const auto retry_at = std::min(deadline, std::chrono::steady_clock::now() + kRequestRetry);
    if (impl_->reply_arrived.wait_until(lock, retry_at,
                                        [&] { return impl_->replies.contains(id); })) {
      break;
    }
    if (std::chrono::steady_clock::now() >= deadline) {
      const std::string why = impl_->supervisor.empty()
                                  ? "no zeusd status seen on DDS domain " +
                                        std::to_string(impl_->config.dds.domain_id) +
                                        " (no supervisor to take a reply from)"
                                  : "no reply from zeusd within " +
                                        std::to_string(impl_->config.reply_timeout.count()) + " ms";
      return Reply{false, true, why, {}, 0};
    }
  }
  Reply reply = impl_->replies[id];
  impl_->replies.erase(id);
  lock.unlock();
  impl_->track_lease(kind, reply);
  return reply;
}

std::optional<std::string> unsupported(const Command& c, const Capabilities& car) {
  const std::string profile = car.vehicle_profile.empty() ? "of this vehicle" : car.vehicle_profile;
  if (c.gear && !car.gear_by_wire)
    return "gear: the vehicle profile " + profile +
           " has no gear command: the gear is not by wire (shift by hand)";
  if (c.torque_nm && !car.torque_longitudinal)
    return "torque: the vehicle profile " + profile +
           " takes no torque command (command an acceleration)";
  if (c.curvature_1pm && !car.curvature_steering)
    return "curvature: the vehicle profile " + profile +
           " states no wheelbase and steer ratio (command a steering angle)";
  return std::nullopt;
}

std::optional<std::string> Client::why_unsupported(const Command& c) const {
  std::lock_guard lock(impl_->mutex);
  if (!impl_->latest_status) return std::nullopt;
  return unsupported(c, impl_->latest_status->capabilities);
}

bool Client::send(const Command& c) {
  if (why_unsupported(c)) return false;
  itf::Command w{};
  w.header.stamp = itf::to_time(hal::realtime_ns());
  itf::set_text(w.header.frame_id, impl_->self_id);
  itf::set_text(w.commander_name, impl_->config.name);
  w.sequence_number = ++impl_->sequence;
  if (c.curvature_1pm) {
    w.steer_mode = zeus_msgs_msg_Command_Constants_STEER_CURVATURE;
    w.curvature_1pm = *c.curvature_1pm;
  } else {
    w.steer_mode = zeus_msgs_msg_Command_Constants_STEER_ANGLE;
    w.steer_rad = c.steer_rad;
  }
  if (c.torque_nm) {
    w.longitudinal_mode = zeus_msgs_msg_Command_Constants_LONGITUDINAL_TORQUE;
    w.torque_nm = *c.torque_nm;
  } else {
    w.longitudinal_mode = zeus_msgs_msg_Command_Constants_LONGITUDINAL_ACCEL;
    w.accel_mps2 = c.accel_mps2;
  }
  w.brake_fraction = c.brake_fraction;
  w.gear = c.gear ? link::to_wire(*c.gear) : itf::kGearUnchanged;
  return send_wire(w);
}

bool Client::send_wire(const itf::Command& command) {
  return impl_->command_writer && impl_->command_writer->write(command);
}

const std::string& Client::identity_name() const {
  return impl_->identity_name;
}
bool Client::can_command() const {
  return impl_->command_writer != nullptr;
}
const std::string& Client::command_refusal() const {
  return impl_->write_refusal;
}
std::string Client::security_diagnosis() const {
  std::string out;
  for (const auto& refusal : itf::security_refusals()) out += (out.empty() ? "" : "; ") + refusal;
  return out;
}

std::uint64_t Client::next_sequence() const {
  return impl_->sequence + 1;
}

std::optional<VehicleState> Client::vehicle_state() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->latest_state;
}

std::optional<Status> Client::status() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->latest_status;
}

void Client::on_vehicle_state(std::function<void(const VehicleState&)> callback) {
  std::lock_guard lock(impl_->mutex);
  impl_->state_callback = std::move(callback);
}

void Client::on_status(std::function<void(const Status&)> callback) {
  std::lock_guard lock(impl_->mutex);
  impl_->status_callback = std::move(callback);
}

std::vector<itf::StaticTransform> Client::static_transforms() const {
  std::lock_guard lock(impl_->mutex);
  const itf::TransformTree* tree = impl_->supervisor_transforms();
  return tree ? tree->transforms() : std::vector<itf::StaticTransform>{};
}

bool Client::wait_for_static_transforms(std::chrono::milliseconds timeout) {
  std::unique_lock lock(impl_->mutex);
  return impl_->transforms_arrived.wait_for(
      lock, timeout, [&] { return impl_->supervisor_transforms() != nullptr; });
}

std::optional<itf::Transform> Client::lookup_transform(std::string_view target,
                                                       std::string_view source) const {
  std::lock_guard lock(impl_->mutex);
  const itf::TransformTree* tree = impl_->supervisor_transforms();
  return tree ? tree->lookup(target, source) : std::nullopt;
}

#define ZEUS_CLIENT_STREAM(METHOD, TYPE, TOPIC)                                                    \
  std::unique_ptr<Stream<itf::TYPE>> Client::METHOD(std::string_view name,                         \
                                                    Stream<itf::TYPE>::Callback cb) {              \
    return std::make_unique<Stream<itf::TYPE>>(impl_->participant.get(), itf::topics::TOPIC(name), \
                                               std::move(cb));                                     \
  }
ZEUS_CLIENT_STREAM(point_cloud, PointCloud2, point_cloud)
ZEUS_CLIENT_STREAM(image, Image, image_raw)
ZEUS_CLIENT_STREAM(compressed_image, CompressedImage, image_compressed)
ZEUS_CLIENT_STREAM(gnss_fix, NavSatFix, gnss_fix)
ZEUS_CLIENT_STREAM(gnss_velocity, TwistWithCovarianceStamped, gnss_velocity)
ZEUS_CLIENT_STREAM(gnss_heading, GnssHeading, gnss_heading)
ZEUS_CLIENT_STREAM(imu, Imu, imu)
#undef ZEUS_CLIENT_STREAM

std::string Client::supervisor_id() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->supervisor;
}

std::string Client::supervisor_source() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->supervisor_source;
}

std::vector<ForeignWriter> Client::foreign_writers() const {
  std::vector<ForeignWriter> out;
  std::string supervisor;
  {
    std::lock_guard lock(impl_->mutex);
    supervisor = impl_->supervisor;
    for (const auto& [key, n] : impl_->foreign) out.push_back({key.first, key.second, n});
  }
  if (supervisor.empty()) return out;
  // Matched but silent writers too: "another writer appeared", before it wrote anything.
  const auto matched = [&](const itf::ReaderBase& reader) {
    std::vector<dds_instance_handle_t> handles(64);
    const dds_return_t n =
        dds_get_matched_publications(reader.handle(), handles.data(), handles.size());
    for (dds_return_t i = 0; i < n && static_cast<std::size_t>(i) < handles.size(); ++i) {
      const std::string owner =
          impl_->owner_of(reader.handle(), handles[static_cast<std::size_t>(i)]);
      if (owner.empty() || owner == supervisor) continue;
      const bool known = std::any_of(out.begin(), out.end(), [&](const ForeignWriter& f) {
        return f.participant == owner && f.topic == reader.topic_name();
      });
      if (!known) out.push_back({owner, reader.topic_name(), 0});
    }
  };
  matched(*impl_->reply_reader);
  matched(*impl_->status_reader);
  matched(*impl_->state_reader);
  return out;
}

std::vector<std::string> Client::take_warnings() {
  // A matched writer of another participant is reported when it appears, before it writes.
  for (const auto& f : foreign_writers()) {
    if (f.ignored > 0) continue;
    std::lock_guard lock(impl_->mutex);
    impl_->note_foreign(f.participant, f.topic);
  }
  std::lock_guard lock(impl_->mutex);
  std::vector<std::string> out(impl_->warnings.begin(), impl_->warnings.end());
  impl_->warnings.clear();
  return out;
}

bool Client::holds_lease() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->lease_held;
}

std::optional<std::string> Client::lease_lost() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->lease_loss;
}

void Client::on_lease_lost(std::function<void(const std::string& why)> callback) {
  std::lock_guard lock(impl_->mutex);
  impl_->lease_lost_callback = std::move(callback);
}

const std::string& Client::id() const {
  return impl_->self_id;
}
dds_entity_t Client::participant() const {
  return impl_->participant.get();
}
const ClientConfig& Client::config() const {
  return impl_->config;
}

}  // namespace zeus::client
