#include "zeus/link/daemon_link.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <deque>
#include <map>
#include <mutex>
#include <type_traits>
#include <unordered_map>

#include "zeus/interface/endpoint.hpp"
#include "zeus/interface/names.hpp"
#include "zeus/interface/text.hpp"
#include "zeus/interface/time.hpp"
#include "zeus/interface/topics.hpp"

namespace zeus::link {

namespace itf = zeus::interface;

const char* to_string(LinkEvent::Kind kind) {
  switch (kind) {
    case LinkEvent::Kind::kCommandRejected:
      return "command rejected";
    case LinkEvent::Kind::kRequestRejected:
      return "request rejected";
    case LinkEvent::Kind::kLeaseAcquired:
      return "lease acquired";
    case LinkEvent::Kind::kLeaseLost:
      return "lease lost";
    case LinkEvent::Kind::kLivelinessLost:
      return "liveliness lost";
    case LinkEvent::Kind::kDeadlineMissed:
      return "deadline missed";
  }
  return "?";
}

namespace {

constexpr std::size_t kMaxEvents = 1024;
// The status's sequence bounds (zeus_msgs.idl).
constexpr std::size_t kMaxStatusFaults = 32;
constexpr std::size_t kMaxStatusSensors = 32;
constexpr std::size_t kMaxKnownWriters = 4096;

Instant system_instant() {
  const auto mono = std::chrono::steady_clock::now().time_since_epoch();
  return Instant{std::chrono::duration_cast<std::chrono::nanoseconds>(mono).count(),
                 itf::now_realtime_ns()};
}

RequestType to_request_type(itf::RequestKind kind) {
  switch (kind) {
    case itf::RequestKind::kArm:
      return RequestType::kArm;
    case itf::RequestKind::kDisarm:
      return RequestType::kDisarm;
    case itf::RequestKind::kEngage:
      return RequestType::kEngage;
    case itf::RequestKind::kDisengage:
      return RequestType::kDisengage;
    case itf::RequestKind::kReset:
      return RequestType::kReset;
    case itf::RequestKind::kEstop:
      return RequestType::kEstop;
  }
  return RequestType::kEstop;
}

safety::Request to_safety_request(RequestType type) {
  switch (type) {
    case RequestType::kArm:
      return safety::Request::kArm;
    case RequestType::kDisarm:
      return safety::Request::kDisarm;
    case RequestType::kEngage:
      return safety::Request::kEngage;
    case RequestType::kDisengage:
      return safety::Request::kDisengage;
    case RequestType::kReset:
      return safety::Request::kReset;
    case RequestType::kEstop:
      return safety::Request::kEstop;
  }
  return safety::Request::kEstop;
}

RequestType from_safety_request(safety::Request request) {
  switch (request) {
    case safety::Request::kArm:
      return RequestType::kArm;
    case safety::Request::kDisarm:
      return RequestType::kDisarm;
    case safety::Request::kEngage:
      return RequestType::kEngage;
    case safety::Request::kDisengage:
      return RequestType::kDisengage;
    case safety::Request::kReset:
      return RequestType::kReset;
    case safety::Request::kEstop:
      return RequestType::kEstop;
  }
  return RequestType::kEstop;
}

itf::RequestKind to_wire_kind(RequestType type) {
  switch (type) {
    case RequestType::kArm:
      return itf::RequestKind::kArm;
    case RequestType::kDisarm:
      return itf::RequestKind::kDisarm;
    case RequestType::kEngage:
      return itf::RequestKind::kEngage;
    case RequestType::kDisengage:
      return itf::RequestKind::kDisengage;
    case RequestType::kReset:
      return itf::RequestKind::kReset;
    case RequestType::kEstop:
      return itf::RequestKind::kEstop;
  }
  return itf::RequestKind::kEstop;
}

// Lazily created writers, one per device name.
template <class T>
class WriterMap {
 public:
  itf::Writer<T>& get(dds_entity_t participant, const std::string& topic) {
    std::lock_guard lock(mutex_);
    auto it = writers_.find(topic);
    if (it == writers_.end()) {
      const auto qos = itf::sensor_writer_qos();
      it = writers_.emplace(topic, std::make_unique<itf::Writer<T>>(participant, topic, qos.get()))
               .first;
    }
    return *it->second;
  }

 private:
  std::mutex mutex_;
  std::map<std::string, std::unique_ptr<itf::Writer<T>>> writers_;
};

}  // namespace

struct DaemonLink::Impl {
  LinkConfig config;
  Clock clock;
  itf::Entity participant;
  std::string self_id;

  mutable std::mutex mutex;
  CommandAuthority authority;
  std::optional<AuthorizedCommand> pending_command;
  RequestQueue requests_waiting;  // per sender, bounded; answers kept per sender for resends
  std::deque<LinkEvent> events;
  std::function<void(DaemonLink::Input)> input_callback;
  std::unordered_map<dds_instance_handle_t, std::string> writer_owner;
  std::string last_mode = safety::to_string(safety::Mode::kStandby);
  std::deque<std::string> recently_lost;  // participants whose liveliness loss was reported
  bool deadline_watch = false;            // a command arrived since the last deadline miss
  std::uint64_t liveliness_lost = 0;
  std::uint64_t deadline_missed = 0;
  std::uint64_t requests = 0;
  std::uint64_t dropped_events = 0;

  std::unique_ptr<itf::Writer<itf::VehicleState>> state_writer;
  std::unique_ptr<itf::Writer<itf::SupervisorStatus>> status_writer;
  std::unique_ptr<itf::Writer<itf::Reply>> reply_writer;
  WriterMap<itf::PointCloud2> clouds;
  WriterMap<itf::Image> images;
  WriterMap<itf::CompressedImage> compressed;
  WriterMap<itf::NavSatFix> fixes;
  WriterMap<itf::TwistWithCovarianceStamped> velocities;
  WriterMap<itf::GnssHeading> headings;
  WriterMap<itf::Imu> imus;
  // Readers last: destroyed first, so no listener runs on a half-destroyed Impl.
  std::unique_ptr<itf::Reader<itf::Command>> command_reader;
  std::unique_ptr<itf::Reader<itf::Request>> request_reader;
  std::unique_ptr<itf::Reader<itf::Heartbeat>> heartbeat_reader;

  Impl(LinkConfig c, Clock clk)
      : config(std::move(c)),
        clock(clk ? std::move(clk) : Clock(system_instant)),
        participant(itf::create_participant(config.dds)),
        authority(config.authority) {
    dds_guid_t guid{};
    dds_get_guid(participant.get(), &guid);
    self_id = itf::to_string(guid);
    const dds_entity_t p = participant.get();
    const auto state_q = itf::state_qos();
    const auto rr_q = itf::request_reply_qos();
    state_writer = std::make_unique<itf::Writer<itf::VehicleState>>(p, itf::topics::kVehicleState,
                                                                    state_q.get());
    status_writer = std::make_unique<itf::Writer<itf::SupervisorStatus>>(
        p, itf::topics::kSupervisorStatus, state_q.get());
    reply_writer = std::make_unique<itf::Writer<itf::Reply>>(p, itf::topics::kReply, rr_q.get());

    const auto cmd_q = itf::command_reader_qos(config.timing);
    command_reader = std::make_unique<itf::Reader<itf::Command>>(
        p, itf::topics::kCommand, cmd_q.get(),
        itf::ReaderEvents{
            [this] { on_commands(); },
            [this](const dds_liveliness_changed_status_t& s) {
              on_liveliness(s, /*heartbeat=*/false);
            },
            [this](const dds_requested_deadline_missed_status_t&) { on_deadline_missed(); }});
    request_reader = std::make_unique<itf::Reader<itf::Request>>(
        p, itf::topics::kRequest, rr_q.get(), itf::ReaderEvents{[this] { on_requests(); }, {}, {}});
    const auto hb_q = itf::heartbeat_reader_qos(config.timing);
    heartbeat_reader = std::make_unique<itf::Reader<itf::Heartbeat>>(
        p, itf::topics::kHeartbeat, hb_q.get(),
        itf::ReaderEvents{[this] { on_heartbeats(); },
                          [this](const dds_liveliness_changed_status_t& s) {
                            on_liveliness(s, /*heartbeat=*/true);
                          },
                          {}});
    command_reader->start();
    request_reader->start();
    heartbeat_reader->start();
  }

  // The participant behind a writer: the identity authority decisions are made on. Taken from
  // DDS discovery data, not from anything the sender writes in the sample.
  std::string owner_of(dds_entity_t reader, dds_instance_handle_t publication) {
    {
      std::lock_guard lock(mutex);
      const auto it = writer_owner.find(publication);
      if (it != writer_owner.end()) return it->second;
    }
    dds_builtintopic_endpoint_t* endpoint = dds_get_matched_publication_data(reader, publication);
    if (endpoint == nullptr) return {};
    std::string id = itf::to_string(endpoint->participant_key);
    dds_builtintopic_free_endpoint(endpoint);
    std::lock_guard lock(mutex);
    if (writer_owner.size() >= kMaxKnownWriters) writer_owner.clear();
    writer_owner.emplace(publication, id);
    return id;
  }

  void push_event(LinkEvent::Kind kind, std::string participant_id, std::string detail,
                  std::int64_t mono_ns) {
    // A sender repeating itself (a flood of the same rejected request) is one event, counted.
    if (kind != LinkEvent::Kind::kLeaseLost && !events.empty() && events.back().kind == kind &&
        events.back().participant == participant_id && events.back().detail == detail &&
        !events.back().lease_end) {
      ++events.back().repeats;
      events.back().mono_ns = mono_ns;
      return;
    }
    if (events.size() >= kMaxEvents) {
      events.pop_front();
      ++dropped_events;
    }
    events.push_back(LinkEvent{kind, std::move(participant_id), std::move(detail), mono_ns, {}});
  }

  void push_loss(const std::optional<LeaseLoss>& loss, std::int64_t mono_ns) {
    if (!loss) return;
    push_event(LinkEvent::Kind::kLeaseLost, loss->holder, to_string(loss->why), mono_ns);
    events.back().lease_end = loss->why;
  }

  void notify(DaemonLink::Input what) {
    std::function<void(DaemonLink::Input)> callback;
    {
      std::lock_guard lock(mutex);
      callback = input_callback;
    }
    if (callback) callback(what);
  }

  void on_commands() {
    bool queued = false;
    bool accepted = false;
    command_reader->take([&](const itf::Command& wire, const dds_sample_info_t& info) {
      const Instant now = clock();
      const std::string sender = owner_of(command_reader->handle(), info.publication_handle);
      auto adapted = to_safety_command(wire, now.mono_ns, config.adapter);
      std::lock_guard lock(mutex);
      queued = true;
      if (const auto* err = std::get_if<AdapterError>(&adapted)) {
        authority.count_invalid(sender, err->message);
        push_event(LinkEvent::Kind::kCommandRejected, sender, authority.last_rejection(),
                   now.mono_ns);
        return;
      }
      const CommandVerdict verdict =
          authority.on_command(now, sender, wire.sequence_number, itf::to_ns(wire.header.stamp));
      if (!verdict.accepted()) {
        push_event(LinkEvent::Kind::kCommandRejected, sender, verdict.detail, now.mono_ns);
        return;
      }
      pending_command = AuthorizedCommand{std::get<safety::Command>(adapted), sender,
                                          itf::to_ns(wire.header.stamp)};
      pending_command->command.lease = verdict.lease;
      deadline_watch = true;
      accepted = true;
    });
    if (queued) notify(accepted ? DaemonLink::Input::kCommand : DaemonLink::Input::kEvent);
  }

  void answer(const std::string& client_id, std::uint64_t request_id, itf::RequestKind kind,
              bool accepted, const std::string& reason, const std::string& state,
              std::int64_t mono_ns) {
    {
      std::lock_guard lock(mutex);
      requests_waiting.remember(client_id, request_id,
                                Answer{static_cast<std::uint8_t>(kind), accepted, reason, state},
                                mono_ns);
    }
    send_reply(client_id, request_id, kind, accepted, reason, state);
  }

  void send_reply(const std::string& client_id, std::uint64_t request_id, itf::RequestKind kind,
                  bool accepted, const std::string& reason, const std::string& state) {
    itf::Reply reply{};
    reply.header.stamp = itf::to_time(itf::now_realtime_ns());
    itf::set_text(reply.header.frame_id, self_id);
    itf::set_text(reply.client_id, client_id);
    reply.request_id = request_id;
    reply.kind = static_cast<std::uint8_t>(kind);
    reply.accepted = accepted;
    itf::set_text(reply.reason, reason);
    itf::set_text(reply.state, state);
    reply_writer->write(reply);
  }

  // Every sample costs at most a lookup before it is known to be a resend or over its
  // sender's budget (RequestQueue): a flood cannot make this thread slow for anyone else.
  void on_requests() {
    bool queued = false;
    bool for_core = false;
    request_reader->take([&](const itf::Request& wire, const dds_sample_info_t& info) {
      const Instant now = clock();
      const std::string sender = owner_of(request_reader->handle(), info.publication_handle);
      const std::string name = itf::text_of(wire.commander_name);
      const auto kind = itf::request_kind_from_code(wire.kind);
      std::string reason;
      std::string mode;
      {
        std::unique_lock lock(mutex);
        const auto seen = requests_waiting.lookup(sender, wire.request_id, now.mono_ns);
        if (seen.seen == RequestQueue::Seen::kAnswered) {
          const Answer cached = *seen.answer;
          lock.unlock();
          send_reply(sender, wire.request_id, static_cast<itf::RequestKind>(cached.kind),
                     cached.accepted, cached.reason, cached.state);
          return;
        }
        // A resend of one still waiting, or one over its sender's budget: nothing to do.
        if (seen.seen == RequestQueue::Seen::kPending ||
            !requests_waiting.admit(sender, now.mono_ns)) {
          return;
        }
        ++requests;
        queued = true;
        mode = last_mode;
        if (!kind) {
          reason = fmt::format("unknown request kind {}", wire.kind);
        } else {
          const RequestType type = to_request_type(*kind);
          const RequestVerdict verdict = authority.check_request(now, sender, name, type);
          if (verdict.allowed) {
            if (requests_waiting.offer(
                    QueuedRequest{sender, name, wire.request_id, type, now.mono_ns})) {
              for_core = true;
              return;
            }
            // Its sender has enough waiting: undo a reservation, drop it (a resend comes).
            authority.finish_request(now, sender, name, type, false);
            return;
          }
          reason = verdict.reason;
        }
        push_event(LinkEvent::Kind::kRequestRejected, sender, reason, now.mono_ns);
      }
      answer(sender, wire.request_id, kind.value_or(itf::RequestKind::kEstop), false, reason, mode,
             now.mono_ns);
    });
    if (queued) notify(for_core ? DaemonLink::Input::kRequest : DaemonLink::Input::kEvent);
  }

  void on_heartbeats() {
    heartbeat_reader->take([&](const itf::Heartbeat&, const dds_sample_info_t& info) {
      const Instant now = clock();
      const std::string sender = owner_of(heartbeat_reader->handle(), info.publication_handle);
      std::lock_guard lock(mutex);
      authority.on_heartbeat(now, sender);
    });
  }

  // A writer stopped being alive: its process died, the network dropped, or it was deleted.
  // A client has two live writers (heartbeat, command) that go together: report it once.
  void on_liveliness(const dds_liveliness_changed_status_t& s, bool heartbeat) {
    if (s.alive_count_change >= 0) return;
    const Instant now = clock();
    const dds_entity_t reader = heartbeat ? heartbeat_reader->handle() : command_reader->handle();
    const std::string who = owner_of(reader, s.last_publication_handle);
    {
      std::lock_guard lock(mutex);
      const bool holder = authority.lease() && authority.lease()->holder == who;
      const bool reported =
          std::find(recently_lost.begin(), recently_lost.end(), who) != recently_lost.end();
      if ((heartbeat || holder) && !(reported && !who.empty())) {
        ++liveliness_lost;
        push_event(LinkEvent::Kind::kLivelinessLost, who,
                   s.not_alive_count_change > 0 ? "lease expired" : "writer gone", now.mono_ns);
        recently_lost.push_back(who);
        if (recently_lost.size() > 64) recently_lost.pop_front();
      }
      push_loss(authority.on_liveliness_lost(who), now.mono_ns);
    }
    notify(DaemonLink::Input::kEvent);
  }

  void on_deadline_missed() {
    const Instant now = clock();
    {
      std::lock_guard lock(mutex);
      if (!deadline_watch || !authority.lease()) return;
      deadline_watch = false;
      ++deadline_missed;
      push_event(LinkEvent::Kind::kDeadlineMissed, authority.lease()->holder,
                 fmt::format("no command for {} ms", config.timing.command_deadline_ns / 1'000'000),
                 now.mono_ns);
    }
    notify(DaemonLink::Input::kEvent);
  }
};

DaemonLink::DaemonLink(LinkConfig config, Clock clock)
    : impl_(std::make_unique<Impl>(std::move(config), std::move(clock))) {}

DaemonLink::~DaemonLink() = default;

void DaemonLink::set_input_callback(std::function<void(Input)> callback) {
  std::lock_guard lock(impl_->mutex);
  impl_->input_callback = std::move(callback);
}

std::optional<AuthorizedCommand> DaemonLink::take_command() {
  std::lock_guard lock(impl_->mutex);
  return std::exchange(impl_->pending_command, std::nullopt);
}

namespace {
std::vector<IncomingRequest> to_incoming(std::vector<QueuedRequest> queued) {
  std::vector<IncomingRequest> out;
  out.reserve(queued.size());
  for (auto& q : queued) {
    out.push_back(IncomingRequest{std::move(q.client_id), std::move(q.client_name), q.request_id,
                                  to_safety_request(q.type), q.received_mono_ns});
  }
  return out;
}
}  // namespace

std::vector<IncomingRequest> DaemonLink::take_requests(std::size_t max) {
  std::lock_guard lock(impl_->mutex);
  return to_incoming(impl_->requests_waiting.take(max));
}

LinkInputs DaemonLink::take_inputs(std::size_t max_requests) {
  std::lock_guard lock(impl_->mutex);
  LinkInputs in;
  in.command = std::exchange(impl_->pending_command, std::nullopt);
  in.requests = to_incoming(impl_->requests_waiting.take(max_requests));
  in.lease = impl_->authority.lease_in_force();
  return in;
}

std::vector<LinkEvent> DaemonLink::take_events() {
  std::lock_guard lock(impl_->mutex);
  std::vector<LinkEvent> out(impl_->events.begin(), impl_->events.end());
  impl_->events.clear();
  return out;
}

void DaemonLink::reply(const IncomingRequest& request, const safety::RequestReply& reply) {
  const Instant now = impl_->clock();
  const RequestType type = from_safety_request(request.request);
  const std::string mode = safety::to_string(reply.mode_after);
  {
    std::lock_guard lock(impl_->mutex);
    impl_->last_mode = mode;
    const bool had_lease = impl_->authority.lease() && !impl_->authority.lease()->provisional;
    impl_->push_loss(impl_->authority.finish_request(now, request.client_id, request.client_name,
                                                     type, reply.accepted),
                     now.mono_ns);
    const auto& lease = impl_->authority.lease();
    if (!had_lease && lease && !lease->provisional && lease->holder == request.client_id) {
      impl_->push_event(LinkEvent::Kind::kLeaseAcquired, request.client_id, request.client_name,
                        now.mono_ns);
    }
  }
  impl_->answer(request.client_id, request.request_id, to_wire_kind(type), reply.accepted,
                reply.accepted ? std::string() : safety::to_string(reply.reason), mode,
                now.mono_ns);
}

void DaemonLink::refuse(const IncomingRequest& request, std::string_view reason,
                        safety::Mode mode) {
  const Instant now = impl_->clock();
  const RequestType type = from_safety_request(request.request);
  {
    std::lock_guard lock(impl_->mutex);
    impl_->authority.finish_request(now, request.client_id, request.client_name, type, false);
  }
  impl_->answer(request.client_id, request.request_id, to_wire_kind(type), false,
                std::string(reason), safety::to_string(mode), now.mono_ns);
}

void DaemonLink::tick() {
  const Instant now = impl_->clock();
  std::lock_guard lock(impl_->mutex);
  impl_->push_loss(impl_->authority.tick(now), now.mono_ns);
}

void DaemonLink::publish_vehicle_state(const itf::VehicleState& state) {
  impl_->state_writer->write(state);
}

void DaemonLink::publish_status(const StatusInputs& in) {
  itf::SupervisorStatus s{};
  const std::string mode = safety::to_string(in.mode);
  std::string commander_id;
  std::string commander_name;
  std::string last_rejection;
  {
    std::lock_guard lock(impl_->mutex);
    impl_->last_mode = mode;
    const auto& c = impl_->authority.counters();
    s.commands_accepted = c.accepted;
    s.rejected_not_commander = c.not_commander;
    s.rejected_stale = c.stale;
    s.rejected_replayed = c.replayed;
    s.rejected_future = c.future;
    s.rejected_invalid = c.invalid;
    s.liveliness_lost = impl_->liveliness_lost;
    s.deadline_missed = impl_->deadline_missed;
    if (const auto& lease = impl_->authority.lease(); lease && !lease->provisional) {
      commander_id = lease->holder;
      commander_name = lease->holder_name;
    }
    last_rejection = impl_->authority.last_rejection();
  }
  s.header.stamp = itf::to_time(itf::now_realtime_ns());
  itf::set_text(s.header.frame_id, impl_->self_id);
  itf::set_text(s.state, mode);
  s.feedback_complete = in.feedback_complete;
  itf::set_text(s.commander_id, commander_id);
  itf::set_text(s.commander_name, commander_name);
  itf::set_text(s.last_rejection, last_rejection);
  s.clamp_events = in.clamp_events;
  s.command_age_s = in.command_age_s;
  s.command_timeout_s = in.command_timeout_s;

  // The sequences are bounded too: a sample beyond a bound would not be written at all.
  using FaultName = std::remove_pointer_t<decltype(s.faults._buffer)>;
  std::vector<FaultName> faults(std::min(in.faults.size(), kMaxStatusFaults));
  for (std::size_t i = 0; i < faults.size(); ++i) itf::set_text(faults[i], in.faults[i]);
  itf::borrow(s.faults, faults.data(), faults.size());

  std::vector<itf::SensorStatus> sensors(std::min(in.sensors.size(), kMaxStatusSensors));
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    const auto& h = in.sensors[i];
    itf::set_text(sensors[i].name, h.name);
    itf::set_text(sensors[i].status, std::string(hal::to_string(h.status)));
    sensors[i].expected_rate_hz = h.expected_rate_hz;
    sensors[i].measured_rate_hz = h.measured_rate_hz;
    sensors[i].age_s =
        h.last_sample_ns == 0 ? -1.0 : static_cast<double>(in.now_mono_ns - h.last_sample_ns) / 1e9;
    sensors[i].errors = h.errors;
    sensors[i].drops = h.drops;
  }
  itf::borrow(s.sensors, sensors.data(), sensors.size());
  impl_->status_writer->write(s);
}

void DaemonLink::publish_point_cloud(std::string_view lidar, const itf::PointCloud2& cloud) {
  impl_->clouds.get(impl_->participant.get(), itf::topics::point_cloud(lidar)).write(cloud);
}
void DaemonLink::publish_image(std::string_view camera, const itf::Image& image) {
  impl_->images.get(impl_->participant.get(), itf::topics::image_raw(camera)).write(image);
}
void DaemonLink::publish_compressed_image(std::string_view camera,
                                          const itf::CompressedImage& image) {
  impl_->compressed.get(impl_->participant.get(), itf::topics::image_compressed(camera))
      .write(image);
}
void DaemonLink::publish_gnss_fix(std::string_view receiver, const itf::NavSatFix& fix) {
  impl_->fixes.get(impl_->participant.get(), itf::topics::gnss_fix(receiver)).write(fix);
}
void DaemonLink::publish_gnss_velocity(std::string_view receiver,
                                       const itf::TwistWithCovarianceStamped& velocity) {
  impl_->velocities.get(impl_->participant.get(), itf::topics::gnss_velocity(receiver))
      .write(velocity);
}
void DaemonLink::publish_gnss_heading(std::string_view receiver, const itf::GnssHeading& heading) {
  impl_->headings.get(impl_->participant.get(), itf::topics::gnss_heading(receiver)).write(heading);
}
void DaemonLink::publish_imu(std::string_view imu, const itf::Imu& imu_sample) {
  impl_->imus.get(impl_->participant.get(), itf::topics::imu(imu)).write(imu_sample);
}

LinkStats DaemonLink::stats() const {
  std::lock_guard lock(impl_->mutex);
  LinkStats stats;
  stats.authority = impl_->authority.counters();
  stats.lease = impl_->authority.lease();
  stats.last_rejection = impl_->authority.last_rejection();
  stats.liveliness_lost = impl_->liveliness_lost;
  stats.deadline_missed = impl_->deadline_missed;
  stats.requests = impl_->requests;
  stats.requests_dropped = impl_->requests_waiting.dropped();
  stats.dropped_events = impl_->dropped_events;
  return stats;
}

std::string DaemonLink::participant_id() const {
  return impl_->self_id;
}

}  // namespace zeus::link
