#include "link_endpoints.hpp"

#include "zeus/hal/clock.hpp"
#include "zeus/interface/keys.hpp"
#include "zeus/interface/names.hpp"
#include "zeus/interface/security.hpp"
#include "zeus/interface/text.hpp"
#include "zeus/interface/time.hpp"
#include "zeus/interface/topics.hpp"
#include "zeus/link/wire_codes.hpp"

namespace zeus::link {

namespace itf = zeus::interface;

namespace {
constexpr std::size_t kMaxKnownWriters = 4096;

// Secured: every client's inbound writers are in their own partition ("zeus.id.<name>"), so
// zeusd reads them all.
itf::QosPtr inbound(itf::QosPtr qos, bool secured) {
  if (secured) {
    const std::string all = std::string(itf::keys::kPartitionPrefix) + "*";
    dds_qset_partition1(qos.get(), all.c_str());
  }
  return qos;
}

std::vector<std::string> partitions_of(const dds_qos_t* qos) {
  std::vector<std::string> out;
  std::uint32_t n = 0;
  char** names = nullptr;
  if (qos == nullptr || !dds_qget_partition(qos, &n, &names)) return out;
  for (std::uint32_t i = 0; i < n; ++i) {
    out.emplace_back(names[i]);
    dds_free(names[i]);
  }
  dds_free(names);
  return out;
}
}  // namespace

LinkEndpoints::LinkEndpoints(const itf::DdsConfig& dds, const itf::LinkTiming& timing,
                             EndpointHandlers handlers)
    : participant_(itf::create_participant(dds)), secured_(!dds.identity.empty()) {
  dds_guid_t guid{};
  dds_get_guid(participant_.get(), &guid);
  self_id_ = itf::to_string(guid);
  const dds_entity_t p = participant_.get();
  const auto state_q = itf::state_qos();
  const auto rr_q = itf::request_reply_qos();
  const auto request_q = inbound(itf::request_reply_qos(), secured_);
  state_writer_ = std::make_unique<itf::Writer<itf::VehicleState>>(p, itf::topics::kVehicleState,
                                                                   state_q.get());
  status_writer_ = std::make_unique<itf::Writer<itf::SupervisorStatus>>(
      p, itf::topics::kSupervisorStatus, state_q.get());
  reply_writer_ = std::make_unique<itf::Writer<itf::Reply>>(p, itf::topics::kReply, rr_q.get());
  const auto tf_q = itf::static_transform_qos();
  tf_static_writer_ =
      std::make_unique<itf::Writer<itf::TFMessage>>(p, itf::topics::kTfStatic, tf_q.get());

  const auto cmd_q = inbound(itf::command_reader_qos(timing), secured_);
  command_reader_ = std::make_unique<itf::Reader<itf::Command>>(
      p, itf::topics::kCommand, cmd_q.get(),
      itf::ReaderEvents{
          handlers.commands,
          [liveliness = handlers.liveliness](const dds_liveliness_changed_status_t& s) {
            liveliness(s, /*heartbeat=*/false);
          },
          [deadline = handlers.deadline_missed](const dds_requested_deadline_missed_status_t&) {
            deadline();
          }});
  request_reader_ = std::make_unique<itf::Reader<itf::Request>>(
      p, itf::topics::kRequest, request_q.get(), itf::ReaderEvents{handlers.requests, {}, {}});
  const auto hb_q = inbound(itf::heartbeat_reader_qos(timing), secured_);
  heartbeat_reader_ = std::make_unique<itf::Reader<itf::Heartbeat>>(
      p, itf::topics::kHeartbeat, hb_q.get(),
      itf::ReaderEvents{
          handlers.heartbeats,
          [liveliness = handlers.liveliness](const dds_liveliness_changed_status_t& s) {
            liveliness(s, /*heartbeat=*/true);
          },
          {}});
}

void LinkEndpoints::start() {
  command_reader_->start();
  request_reader_->start();
  heartbeat_reader_->start();
}

dds_entity_t LinkEndpoints::reader_handle(Inbound reader) const {
  switch (reader) {
    case Inbound::kCommand:
      return command_reader_->handle();
    case Inbound::kRequest:
      return request_reader_->handle();
    case Inbound::kHeartbeat:
      return heartbeat_reader_->handle();
  }
  return 0;
}

std::string LinkEndpoints::sender_of(Inbound reader, dds_instance_handle_t publication) {
  {
    std::lock_guard lock(owners_mutex_);
    const auto it = writer_owner_.find(publication);
    if (it != writer_owner_.end()) return it->second;
  }
  dds_builtintopic_endpoint_t* endpoint =
      dds_get_matched_publication_data(reader_handle(reader), publication);
  if (endpoint == nullptr) return {};
  std::string id = itf::to_string(endpoint->participant_key);
  const std::string subject = secured_ ? itf::authenticated_name(partitions_of(endpoint->qos)) : "";
  dds_builtintopic_free_endpoint(endpoint);
  std::lock_guard lock(owners_mutex_);
  if (writer_owner_.size() >= kMaxKnownWriters) {
    writer_owner_.clear();
    participant_subject_.clear();
  }
  writer_owner_.emplace(publication, id);
  if (!subject.empty()) participant_subject_[id] = subject;
  return id;
}

std::string LinkEndpoints::subject_of(const std::string& participant) {
  std::lock_guard lock(owners_mutex_);
  const auto it = participant_subject_.find(participant);
  return it == participant_subject_.end() ? std::string() : it->second;
}

void LinkEndpoints::write_reply(const std::string& client_id, std::uint64_t request_id,
                                const Answer& answer) {
  itf::Reply reply{};
  reply.header.stamp = itf::to_time(hal::realtime_ns());
  itf::set_text(reply.header.frame_id, self_id_);
  itf::set_text(reply.client_id, client_id);
  reply.request_id = request_id;
  reply.kind = answer.kind;
  reply.accepted = answer.accepted;
  itf::set_text(reply.reason, answer.reason);
  reply.mode = to_wire(answer.mode);
  reply_writer_->write(reply);
}

}  // namespace zeus::link
