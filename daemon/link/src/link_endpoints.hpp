// The DDS side of DaemonLink: zeusd's participant, its readers (commands, requests, heartbeats;
// their listeners call the handlers given at construction, once start() enables them), its
// writers (vehicle state, supervisor status, replies, static transforms, and one sensor writer
// per device, made on first use), and who is behind a writer (from discovery data, never from the
// sample). Thread-safe.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>

#include "zeus/hal/priority_mutex.hpp"
#include "zeus/interface/dds_config.hpp"
#include "zeus/interface/endpoint.hpp"
#include "zeus/interface/messages.hpp"
#include "zeus/interface/qos.hpp"
#include "zeus/link/request_queue.hpp"

namespace zeus::link {

// Lazily created writers, one per device name.
template <class T>
class WriterMap {
 public:
  interface::Writer<T>& get(dds_entity_t participant, const std::string& topic) {
    std::lock_guard lock(mutex_);
    auto it = writers_.find(topic);
    if (it == writers_.end()) {
      const auto qos = interface::sensor_writer_qos();
      it =
          writers_
              .emplace(topic, std::make_unique<interface::Writer<T>>(participant, topic, qos.get()))
              .first;
    }
    return *it->second;
  }

  private : hal::PriorityMutex mutex_;
  std::map<std::string, std::unique_ptr<interface::Writer<T>>> writers_;
};

// What the listeners call (on Cyclone's threads).
struct EndpointHandlers {
  std::function<void()> commands;  // samples to take with take_commands()
  std::function<void()> requests;
  std::function<void()> heartbeats;
  // A command or heartbeat writer's liveliness changed (`heartbeat`: which reader saw it).
  std::function<void(const dds_liveliness_changed_status_t&, bool heartbeat)> liveliness;
  std::function<void()> deadline_missed;  // the command stream paused past its deadline
};

class LinkEndpoints {
 public:
  enum class Inbound : std::uint8_t { kCommand, kRequest, kHeartbeat };

  LinkEndpoints(const interface::DdsConfig& dds, const interface::LinkTiming& timing,
                EndpointHandlers handlers);
  // Enables the listeners (and delivers what arrived before): call once the handlers' owner
  // is complete.
  void start();

  const std::string& self_id() const { return self_id_; }
  dds_entity_t participant() const { return participant_.get(); }

  // The participant behind the writer of a sample taken on `reader`: the identity authority
  // decisions are made on ("" when discovery does not know it).
  std::string sender_of(Inbound reader, dds_instance_handle_t publication);
  // On a secured link: the authenticated name of a participant sender_of() returned ("" on an
  // unsecured link). Its writers' partition is the one its permissions allow, which the
  // access-control plugin checked against the permissions signed for its certificate.
  std::string subject_of(const std::string& participant);
  bool secured() const { return secured_; }

  template <class Fn>
  void take_commands(Fn&& fn) {
    command_reader_->take(std::forward<Fn>(fn));
  }
  template <class Fn>
  void take_requests(Fn&& fn) {
    request_reader_->take(std::forward<Fn>(fn));
  }
  template <class Fn>
  void take_heartbeats(Fn&& fn) {
    heartbeat_reader_->take(std::forward<Fn>(fn));
  }

  void write_reply(const std::string& client_id, std::uint64_t request_id, const Answer& answer);
  void write_vehicle_state(const interface::VehicleState& state) { state_writer_->write(state); }
  bool write_static_transforms(const interface::TFMessage& message) {
    return tf_static_writer_->write(message);
  }
  const interface::Writer<interface::SupervisorStatus>& status_writer() const {
    return *status_writer_;
  }

  // A sensor sample on its topic (the topic's writer is made on first use).
  void
  write_sensor(const std::string& topic, const interface::PointCloud2& cloud) {
    clouds_.get(participant(), topic).write(cloud);
  }
  void write_sensor(const std::string& topic, const interface::Image& image) {
    images_.get(participant(), topic).write(image);
  }
  void write_sensor(const std::string& topic, const interface::CompressedImage& image) {
    compressed_.get(participant(), topic).write(image);
  }
  void write_sensor(const std::string& topic, const interface::NavSatFix& fix) {
    fixes_.get(participant(), topic).write(fix);
  }
  void write_sensor(const std::string& topic,
                    const interface::TwistWithCovarianceStamped& velocity) {
    velocities_.get(participant(), topic).write(velocity);
  }
  void write_sensor(const std::string& topic, const interface::GnssHeading& heading) {
    headings_.get(participant(), topic).write(heading);
  }
  void write_sensor(const std::string& topic, const interface::Imu& imu) {
    imus_.get(participant(), topic).write(imu);
  }
  std::uint32_t point_cloud_readers(const std::string& topic) {
    return clouds_.get(participant(), topic).matched_readers();
  }
  std::uint32_t image_readers(const std::string& topic) {
    return images_.get(participant(), topic).matched_readers();
  }
  std::uint32_t compressed_image_readers(const std::string& topic) {
    return compressed_.get(participant(), topic).matched_readers();
  }

 private:
  dds_entity_t reader_handle(Inbound reader) const;

  interface::Entity participant_;
  std::string self_id_;
  bool secured_ = false;
  hal::PriorityMutex owners_mutex_;
  std::unordered_map<dds_instance_handle_t, std::string> writer_owner_;
  std::unordered_map<std::string, std::string> participant_subject_;
  std::unique_ptr<interface::Writer<interface::VehicleState>> state_writer_;
  std::unique_ptr<interface::Writer<interface::SupervisorStatus>> status_writer_;
  std::unique_ptr<interface::Writer<interface::Reply>> reply_writer_;
  std::unique_ptr<interface::Writer<interface::TFMessage>> tf_static_writer_;
  WriterMap<interface::PointCloud2> clouds_;
  WriterMap<interface::Image> images_;
  WriterMap<interface::CompressedImage> compressed_;
  WriterMap<interface::NavSatFix> fixes_;
  WriterMap<interface::TwistWithCovarianceStamped> velocities_;
  WriterMap<interface::GnssHeading> headings_;
  WriterMap<interface::Imu> imus_;
  // Readers last: destroyed first, so no listener runs on half-destroyed endpoints.
  std::unique_ptr<interface::Reader<interface::Command>> command_reader_;
  std::unique_ptr<interface::Reader<interface::Request>> request_reader_;
  std::unique_ptr<interface::Reader<interface::Heartbeat>> heartbeat_reader_;
};

}  // namespace zeus::link
