#include "zeus/link/daemon_link.hpp"

#include <chrono>
#include <mutex>
#include <utility>

#include "link_endpoints.hpp"
#include "link_inbox.hpp"
#include "supervisor_status.hpp"
#include "zeus/hal/clock.hpp"
#include "zeus/hal/priority_mutex.hpp"
#include "zeus/interface/names.hpp"
#include "zeus/interface/security.hpp"
#include "zeus/interface/text.hpp"
#include "zeus/interface/time.hpp"
#include "zeus/interface/topics.hpp"
#include "zeus/link/wire_codes.hpp"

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
    case LinkEvent::Kind::kSecurityRefused:
      return "security refused";
  }
  return "?";
}

namespace {

Instant system_instant() {
  return Instant{hal::monotonic_ns(), hal::realtime_ns()};
}

}  // namespace

// Bridges the DDS endpoints and the request handling: each listener callback reads the clock,
// finds the sender, lets the inbox judge the sample, writes what must be answered and tells
// zeusd what was queued.
struct DaemonLink::Impl {
  LinkConfig config;
  Clock clock;
  LinkInbox inbox;
  hal::PriorityMutex callback_mutex;
  std::function<void(DaemonLink::Input)> input_callback;
  std::size_t refusals_reported = 0;  // of itf::security_refusals()
  LinkEndpoints endpoints;            // last: its readers (listeners) are destroyed first

  Impl(LinkConfig c, Clock clk)
      : config(std::move(c)),
        clock(clk ? std::move(clk) : Clock(system_instant)),
        inbox(config.authority, config.timing.command_deadline_ns),
        endpoints(config.dds, config.timing,
                  EndpointHandlers{[this] { on_commands(); }, [this] { on_requests(); },
                                   [this] { on_heartbeats(); },
                                   [this](const dds_liveliness_changed_status_t& s,
                                          bool heartbeat) { on_liveliness(s, heartbeat); },
                                   [this] { on_deadline_missed(); }}) {
    endpoints.start();
  }

  void notify(DaemonLink::Input what) {
    std::function<void(DaemonLink::Input)> callback;
    {
      std::lock_guard lock(callback_mutex);
      callback = input_callback;
    }
    if (callback) callback(what);
  }

  // Remembered for resends, then sent.
  void answer(const std::string& client_id, std::uint64_t request_id, const Answer& given,
              std::int64_t mono_ns) {
    inbox.remember(client_id, request_id, given, mono_ns);
    endpoints.write_reply(client_id, request_id, given);
  }

  void on_commands() {
    bool queued = false;
    bool accepted = false;
    endpoints.take_commands([&](const itf::Command& wire, const dds_sample_info_t& info) {
      const Instant now = clock();
      const std::string sender =
          endpoints.sender_of(LinkEndpoints::Inbound::kCommand, info.publication_handle);
      const auto adapted = to_safety_command(wire, now.mono_ns, config.adapter);
      queued = true;
      if (inbox.on_command(now, sender, adapted, wire.sequence_number,
                           itf::to_ns(wire.header.stamp))) {
        accepted = true;
      }
    });
    if (queued) notify(accepted ? DaemonLink::Input::kCommand : DaemonLink::Input::kEvent);
  }

  void on_requests() {
    using What = LinkInbox::RequestOutcome::What;
    bool queued = false;
    bool for_core = false;
    endpoints.take_requests([&](const itf::Request& wire, const dds_sample_info_t& info) {
      const Instant now = clock();
      const std::string sender =
          endpoints.sender_of(LinkEndpoints::Inbound::kRequest, info.publication_handle);
      const std::string name = itf::text_of(wire.commander_name);
      const LinkInbox::RequestOutcome outcome = inbox.on_request(
          now, sender, name, wire.request_id, wire.kind, endpoints.subject_of(sender));
      switch (outcome.what) {
        case What::kRepeat:
          endpoints.write_reply(sender, wire.request_id, *outcome.answer);
          break;
        case What::kIgnored:
          break;
        case What::kQueued:
          queued = true;
          for_core = true;
          break;
        case What::kDropped:
          queued = true;
          break;
        case What::kRefused:
          queued = true;
          answer(sender, wire.request_id, Answer{wire.kind, false, outcome.reason, outcome.mode},
                 now.mono_ns);
          break;
      }
    });
    if (queued) notify(for_core ? DaemonLink::Input::kRequest : DaemonLink::Input::kEvent);
  }

  void on_heartbeats() {
    endpoints.take_heartbeats([&](const itf::Heartbeat&, const dds_sample_info_t& info) {
      const Instant now = clock();
      inbox.on_heartbeat(
          now, endpoints.sender_of(LinkEndpoints::Inbound::kHeartbeat, info.publication_handle));
    });
  }

  // A writer stopped being alive: its process died, the network dropped, or it was deleted.
  void on_liveliness(const dds_liveliness_changed_status_t& s, bool heartbeat) {
    if (s.alive_count_change >= 0) return;
    const Instant now = clock();
    const std::string who = endpoints.sender_of(
        heartbeat ? LinkEndpoints::Inbound::kHeartbeat : LinkEndpoints::Inbound::kCommand,
        s.last_publication_handle);
    inbox.on_liveliness_lost(now, who, heartbeat, s.not_alive_count_change > 0);
    notify(DaemonLink::Input::kEvent);
  }

  void on_deadline_missed() {
    if (inbox.on_deadline_missed(clock())) notify(DaemonLink::Input::kEvent);
  }
};

DaemonLink::DaemonLink(LinkConfig config, Clock clock)
    : impl_(std::make_unique<Impl>(std::move(config), std::move(clock))) {}

DaemonLink::~DaemonLink() = default;

void DaemonLink::set_input_callback(std::function<void(Input)> callback) {
  std::lock_guard lock(impl_->callback_mutex);
  impl_->input_callback = std::move(callback);
}

std::optional<AuthorizedCommand> DaemonLink::take_command() {
  return impl_->inbox.take_command();
}

std::vector<IncomingRequest> DaemonLink::take_requests(std::size_t max) {
  return impl_->inbox.take_requests(max);
}

LinkInputs DaemonLink::take_inputs(std::size_t max_requests) {
  LinkInbox::Taken taken = impl_->inbox.take(max_requests);
  LinkInputs in;
  in.command = std::move(taken.command);
  in.requests = std::move(taken.requests);
  in.lease = taken.lease;
  return in;
}

std::vector<LinkEvent> DaemonLink::take_events() {
  std::vector<LinkEvent> events = impl_->inbox.take_events();
  if (!impl_->endpoints.secured()) return events;
  const auto refusals = itf::security_refusals();
  // The list keeps the newest 32: when it was cut, report what is new at its end.
  if (impl_->refusals_reported > refusals.size()) impl_->refusals_reported = 0;
  for (; impl_->refusals_reported < refusals.size(); ++impl_->refusals_reported) {
    events.push_back(LinkEvent{LinkEvent::Kind::kSecurityRefused,
                               {},
                               refusals[impl_->refusals_reported],
                               impl_->clock().mono_ns,
                               std::nullopt,
                               1});
  }
  return events;
}

void DaemonLink::reply(const IncomingRequest& request, const safety::RequestReply& reply) {
  const Instant now = impl_->clock();
  impl_->inbox.on_decided(now, request, reply.accepted, reply.mode_after);
  impl_->answer(
      request.client_id, request.request_id,
      Answer{to_wire(request.request), reply.accepted,
             reply.accepted ? std::string() : safety::to_string(reply.reason), reply.mode_after},
      now.mono_ns);
}

void DaemonLink::refuse(const IncomingRequest& request, std::string_view reason,
                        safety::Mode mode) {
  const Instant now = impl_->clock();
  impl_->inbox.on_refused(now, request);
  impl_->answer(request.client_id, request.request_id,
                Answer{to_wire(request.request), false, std::string(reason), mode}, now.mono_ns);
}

void DaemonLink::tick() {
  impl_->inbox.tick(impl_->clock());
}

void DaemonLink::publish_vehicle_state(const itf::VehicleState& state) {
  impl_->endpoints.write_vehicle_state(state);
}

void DaemonLink::publish_status(const StatusInputs& in) {
  const LinkStatusView view = impl_->inbox.status_view(in.mode);
  write_supervisor_status(impl_->endpoints.status_writer(), impl_->endpoints.self_id(), in.mode, in,
                          view, impl_->config.adapter);
}

bool DaemonLink::publish_static_transforms(const std::vector<itf::StaticTransform>& transforms,
                                           std::int64_t stamp_ns) {
  std::vector<itf::TransformStamped> storage;
  const itf::TFMessage message = itf::to_wire(transforms, stamp_ns, storage);
  return impl_->endpoints.write_static_transforms(message);
}

void DaemonLink::publish_point_cloud(std::string_view lidar, const itf::PointCloud2& cloud) {
  impl_->endpoints.write_sensor(itf::topics::point_cloud(lidar), cloud);
}
void DaemonLink::publish_image(std::string_view camera, const itf::Image& image) {
  impl_->endpoints.write_sensor(itf::topics::image_raw(camera), image);
}
void DaemonLink::publish_compressed_image(std::string_view camera,
                                          const itf::CompressedImage& image) {
  impl_->endpoints.write_sensor(itf::topics::image_compressed(camera), image);
}
bool DaemonLink::point_cloud_read(std::string_view lidar) {
  return impl_->endpoints.point_cloud_readers(itf::topics::point_cloud(lidar)) > 0;
}
bool DaemonLink::image_read(std::string_view camera) {
  return impl_->endpoints.image_readers(itf::topics::image_raw(camera)) > 0;
}
bool DaemonLink::compressed_image_read(std::string_view camera) {
  return impl_->endpoints.compressed_image_readers(itf::topics::image_compressed(camera)) > 0;
}
void DaemonLink::publish_gnss_fix(std::string_view receiver, const itf::NavSatFix& fix) {
  impl_->endpoints.write_sensor(itf::topics::gnss_fix(receiver), fix);
}
void DaemonLink::publish_gnss_velocity(std::string_view receiver,
                                       const itf::TwistWithCovarianceStamped& velocity) {
  impl_->endpoints.write_sensor(itf::topics::gnss_velocity(receiver), velocity);
}
void DaemonLink::publish_gnss_heading(std::string_view receiver, const itf::GnssHeading& heading) {
  impl_->endpoints.write_sensor(itf::topics::gnss_heading(receiver), heading);
}
void DaemonLink::publish_imu(std::string_view imu, const itf::Imu& imu_sample) {
  impl_->endpoints.write_sensor(itf::topics::imu(imu), imu_sample);
}

LinkStats DaemonLink::stats() const {
  return impl_->inbox.stats();
}

std::string DaemonLink::participant_id() const {
  return impl_->endpoints.self_id();
}

}  // namespace zeus::link
