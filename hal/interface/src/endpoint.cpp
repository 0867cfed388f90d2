#include "zeus/interface/endpoint.hpp"

#include <fmt/format.h>

namespace zeus::interface {

dds_entity_t check_dds(dds_entity_t rc, std::string_view what) {
  if (rc < 0) throw DdsError(what, rc);
  return rc;
}

// Topics belong to the participant and are deleted with it.
dds_entity_t create_topic(dds_entity_t participant, const dds_topic_descriptor_t* descriptor,
                          const std::string& name) {
  return check_dds(dds_create_topic(participant, descriptor, name.c_str(), nullptr, nullptr),
                   fmt::format("dds_create_topic {} ({})", name, descriptor->m_typename));
}

ReaderBase::ReaderBase(dds_entity_t participant, const dds_topic_descriptor_t* descriptor,
                       const std::string& topic, const dds_qos_t* qos, ReaderEvents events)
    : topic_name_(topic), events_(std::move(events)) {
  const dds_entity_t t = create_topic(participant, descriptor, topic);
  reader_ = Entity(
      check_dds(dds_create_reader(participant, t, qos, nullptr), "dds_create_reader " + topic));
}

void ReaderBase::start() {
  dds_listener_t* listener = dds_create_listener(this);
  if (events_.data_available) dds_lset_data_available(listener, &ReaderBase::on_data);
  if (events_.liveliness_changed) dds_lset_liveliness_changed(listener, &ReaderBase::on_liveliness);
  if (events_.deadline_missed) {
    dds_lset_requested_deadline_missed(listener, &ReaderBase::on_deadline);
  }
  const dds_return_t rc = dds_set_listener(reader_.get(), listener);
  dds_delete_listener(listener);
  check_dds(rc, "dds_set_listener " + topic_name_);
  if (events_.data_available) events_.data_available();
}

SampleSlots::SampleSlots(const dds_topic_descriptor_t* descriptor) : descriptor_(descriptor) {
  for (auto& slot : slots_) slot = dds_alloc(descriptor_->m_size);  // zeroed: empty sequences
}

SampleSlots::~SampleSlots() {
  for (auto* slot : slots_) dds_sample_free(slot, descriptor_, DDS_FREE_ALL);
}

// Deleting the reader waits for a running listener callback to finish, so `this` stays valid.
ReaderBase::~ReaderBase() {
  reader_.reset();
}

std::uint32_t ReaderBase::matched_writers() const {
  dds_subscription_matched_status_t s{};
  dds_get_subscription_matched_status(reader_.get(), &s);
  return s.current_count;
}

void ReaderBase::on_data(dds_entity_t, void* self) {
  static_cast<ReaderBase*>(self)->events_.data_available();
}
void ReaderBase::on_liveliness(dds_entity_t, dds_liveliness_changed_status_t s, void* self) {
  static_cast<ReaderBase*>(self)->events_.liveliness_changed(s);
}
void ReaderBase::on_deadline(dds_entity_t, dds_requested_deadline_missed_status_t s, void* self) {
  static_cast<ReaderBase*>(self)->events_.deadline_missed(s);
}

}  // namespace zeus::interface
