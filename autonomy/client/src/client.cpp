#include "zeus/client/client.hpp"

#include <atomic>
#include <condition_variable>
#include <map>
#include <mutex>
#include <thread>

#include "zeus/interface/endpoint.hpp"
#include "zeus/interface/names.hpp"
#include "zeus/interface/time.hpp"
#include "zeus/interface/topics.hpp"

namespace zeus::client {

namespace itf = zeus::interface;

namespace {

constexpr auto kRequestRetry = std::chrono::milliseconds(200);

std::string str(const char* s) {
  return s ? std::string(s) : std::string();
}
char* c_str(const std::string& s) {
  return const_cast<char*>(s.c_str());
}

VehicleState from_wire(const itf::VehicleState& w) {
  VehicleState s;
  s.stamp_ns = itf::to_ns(w.header.stamp);
  s.speed_mps = w.speed_mps;
  s.steer_rad = w.steer_rad;
  s.steer_rate_radps = w.steer_rate_radps;
  s.gear = static_cast<Gear>(w.gear);
  s.throttle_fraction = w.throttle_fraction;
  s.brake_fraction = w.brake_fraction;
  for (int i = 0; i < 4; ++i) s.wheel_speed_mps[i] = w.wheel_speed_mps[i];
  s.bywire_enabled = w.bywire_enabled;
  s.bywire_fault = w.bywire_fault;
  s.driver_override = w.driver_override;
  return s;
}

Status from_wire(const itf::SupervisorStatus& w) {
  Status s;
  s.stamp_ns = itf::to_ns(w.header.stamp);
  s.state = str(w.state);
  for (std::uint32_t i = 0; i < w.faults._length; ++i) s.faults.push_back(str(w.faults._buffer[i]));
  s.feedback_complete = w.feedback_complete;
  s.commander_id = str(w.commander_id);
  s.commander_name = str(w.commander_name);
  s.commands_accepted = w.commands_accepted;
  s.rejected_not_commander = w.rejected_not_commander;
  s.rejected_stale = w.rejected_stale;
  s.rejected_replayed = w.rejected_replayed;
  s.rejected_future = w.rejected_future;
  s.rejected_invalid = w.rejected_invalid;
  s.liveliness_lost = w.liveliness_lost;
  s.deadline_missed = w.deadline_missed;
  s.last_rejection = str(w.last_rejection);
  s.clamp_events = w.clamp_events;
  s.command_age_s = w.command_age_s;
  s.command_timeout_s = w.command_timeout_s;
  for (std::uint32_t i = 0; i < w.sensors._length; ++i) {
    const auto& x = w.sensors._buffer[i];
    s.sensors.push_back(SensorStatus{str(x.name), str(x.status), x.expected_rate_hz,
                                     x.measured_rate_hz, x.age_s, x.errors, x.drops});
  }
  return s;
}

}  // namespace

struct Client::Impl {
  ClientConfig config;
  itf::Entity participant;
  std::string self_id;
  std::atomic<std::uint64_t> sequence{0};
  std::atomic<std::uint64_t> request_id{0};

  mutable std::mutex mutex;
  std::condition_variable reply_arrived;
  std::condition_variable status_arrived;
  std::map<std::uint64_t, Reply> replies;  // by request id, until the caller collects
  std::optional<VehicleState> latest_state;
  std::optional<Status> latest_status;
  std::function<void(const VehicleState&)> state_callback;
  std::function<void(const Status&)> status_callback;

  std::unique_ptr<itf::Writer<itf::Command>> command_writer;
  std::unique_ptr<itf::Writer<itf::Request>> request_writer;
  std::unique_ptr<itf::Writer<itf::Heartbeat>> heartbeat_writer;
  std::unique_ptr<itf::Reader<itf::Reply>> reply_reader;
  std::unique_ptr<itf::Reader<itf::VehicleState>> state_reader;
  std::unique_ptr<itf::Reader<itf::SupervisorStatus>> status_reader;
  std::jthread heartbeat_thread;  // last: stopped and joined first

  explicit Impl(ClientConfig c)
      : config(std::move(c)), participant(itf::create_participant(config.dds)) {
    dds_guid_t guid{};
    dds_get_guid(participant.get(), &guid);
    self_id = itf::to_string(guid);
    const dds_entity_t p = participant.get();
    const auto cmd_q = itf::command_writer_qos(config.timing);
    const auto hb_q = itf::heartbeat_writer_qos(config.timing);
    const auto rr_q = itf::request_reply_qos();
    const auto state_q = itf::state_qos();
    command_writer =
        std::make_unique<itf::Writer<itf::Command>>(p, itf::topics::kCommand, cmd_q.get());
    request_writer =
        std::make_unique<itf::Writer<itf::Request>>(p, itf::topics::kRequest, rr_q.get());
    heartbeat_writer =
        std::make_unique<itf::Writer<itf::Heartbeat>>(p, itf::topics::kHeartbeat, hb_q.get());
    reply_reader = std::make_unique<itf::Reader<itf::Reply>>(
        p, itf::topics::kReply, rr_q.get(), itf::ReaderEvents{[this] { on_replies(); }, {}, {}});
    state_reader = std::make_unique<itf::Reader<itf::VehicleState>>(
        p, itf::topics::kVehicleState, state_q.get(),
        itf::ReaderEvents{[this] { on_state(); }, {}, {}});
    status_reader = std::make_unique<itf::Reader<itf::SupervisorStatus>>(
        p, itf::topics::kSupervisorStatus, state_q.get(),
        itf::ReaderEvents{[this] { on_status(); }, {}, {}});
    for (itf::ReaderBase* r : {static_cast<itf::ReaderBase*>(reply_reader.get()),
                               static_cast<itf::ReaderBase*>(state_reader.get()),
                               static_cast<itf::ReaderBase*>(status_reader.get())}) {
      r->start();
    }
    heartbeat_thread = std::jthread([this](const std::stop_token& stop) { heartbeat_loop(stop); });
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
      hb.header.stamp = itf::to_time(itf::now_realtime_ns());
      hb.header.frame_id = c_str(self_id);
      hb.commander_name = c_str(config.name);
      hb.sequence_number = ++n;
      heartbeat_writer->write(hb);
      cv.wait_for(lock, stop, config.heartbeat_period, [] { return false; });
    }
  }

  void on_replies() {
    bool any = false;
    reply_reader->take([&](const itf::Reply& r, const dds_sample_info_t&) {
      if (str(r.client_id) != self_id) return;  // someone else's
      std::lock_guard lock(mutex);
      replies[r.request_id] = Reply{r.accepted, false, str(r.reason), str(r.state)};
      any = true;
    });
    if (any) reply_arrived.notify_all();
  }

  void on_state() {
    state_reader->take([&](const itf::VehicleState& w, const dds_sample_info_t&) {
      const VehicleState s = from_wire(w);
      std::function<void(const VehicleState&)> cb;
      {
        std::lock_guard lock(mutex);
        latest_state = s;
        cb = state_callback;
      }
      if (cb) cb(s);
    });
  }

  void on_status() {
    status_reader->take([&](const itf::SupervisorStatus& w, const dds_sample_info_t&) {
      Status s = from_wire(w);
      std::function<void(const Status&)> cb;
      {
        std::lock_guard lock(mutex);
        latest_status = s;
        cb = status_callback;
      }
      status_arrived.notify_all();
      if (cb) cb(s);
    });
  }
};

Client::Client(ClientConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {}
Client::~Client() = default;

bool Client::wait_for_daemon(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (impl_->command_writer->matched_readers() > 0 &&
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

Reply Client::request(RequestKind kind) {
  const std::uint64_t id = ++impl_->request_id;
  itf::Request r{};
  r.header.stamp = itf::to_time(itf::now_realtime_ns());
  r.header.frame_id = c_str(impl_->self_id);
  r.commander_name = c_str(impl_->config.name);
  r.request_id = id;
  r.kind = static_cast<std::uint8_t>(kind);
  // Resent (same id) until answered: right after discovery the daemon may not have matched
  // our reply reader yet; it decides each id once and repeats its answer.
  const auto deadline = std::chrono::steady_clock::now() + impl_->config.reply_timeout;
  std::unique_lock lock(impl_->mutex);
  for (;;) {
    lock.unlock();
    const bool written = impl_->request_writer->write(r);
    lock.lock();
    if (!written) return Reply{false, false, "request could not be sent", {}};
    const auto retry_at = std::min(deadline, std::chrono::steady_clock::now() + kRequestRetry);
    if (impl_->reply_arrived.wait_until(lock, retry_at,
                                        [&] { return impl_->replies.contains(id); })) {
      break;
    }
    if (std::chrono::steady_clock::now() >= deadline) {
      return Reply{false,
                   true,
                   "no reply from zeusd within " +
                       std::to_string(impl_->config.reply_timeout.count()) + " ms",
                   {}};
    }
  }
  Reply reply = impl_->replies[id];
  impl_->replies.erase(id);
  return reply;
}

bool Client::send(const Command& c) {
  itf::Command w{};
  w.header.stamp = itf::to_time(itf::now_realtime_ns());
  w.header.frame_id = c_str(impl_->self_id);
  w.commander_name = c_str(impl_->config.name);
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
  w.gear = c.gear ? static_cast<std::uint8_t>(*c.gear) : itf::kGearUnchanged;
  return send_wire(w);
}

bool Client::send_wire(const itf::Command& command) {
  return impl_->command_writer->write(command);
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
