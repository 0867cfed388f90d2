// zeus client library: what an autonomy stack links to talk to zeusd.
//
//   zeus::client::Client car({.name = "planner"});
//   car.wait_for_daemon(2s) && car.wait_for_vehicle(2s);
//   if (!car.arm() || !car.engage()) ...;         // replies say why not
//   car.send({.steer_rad = 0.1, .accel_mps2 = 0.5});
//   car.on_vehicle_state([](const VehicleState& s) { ... });
//
// A background thread writes the heartbeat that keeps the client's DDS liveliness (and so its
// command lease) alive; if the process dies the daemon notices within the liveliness lease.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "zeus/client/stream.hpp"
#include "zeus/interface/dds_config.hpp"
#include "zeus/interface/messages.hpp"
#include "zeus/interface/qos.hpp"

namespace zeus::client {

using interface::Gear;
using interface::RequestKind;

struct ClientConfig {
  std::string name = "client";  // shown in status as the commander's name
  interface::DdsConfig dds {
    interface::domain_from_env(), {}
  };
  interface::LinkTiming timing {};
  std::chrono::milliseconds heartbeat_period{20};  // well inside timing.liveliness_lease_ns
  std::chrono::milliseconds reply_timeout{1000};
};

// One drive command. Steering by angle unless curvature is set; acceleration unless torque is.
struct Command {
  double steer_rad = 0.0;
  std::optional<double> curvature_1pm{};
  double accel_mps2 = 0.0;
  std::optional<double> torque_nm{};
  double brake_fraction = 0.0;  // 0..1 of full braking
  std::optional<Gear> gear;     // nullopt = keep the current gear
};

struct Reply {
  bool accepted = false;
  bool timed_out = false;  // no reply within reply_timeout (daemon not running?)
  std::string reason;      // why refused
  std::string state;       // supervisor state after the request
  explicit operator bool() const { return accepted; }
};

struct VehicleState {
  std::int64_t stamp_ns = 0;
  double speed_mps = 0.0;
  double steer_rad = 0.0;
  double steer_rate_radps = 0.0;
  Gear gear = Gear::kUnknown;
  double throttle_fraction = 0.0;
  double brake_fraction = 0.0;
  double wheel_speed_mps[4] = {};
  bool bywire_enabled = false;
  bool bywire_fault = false;
  bool driver_override = false;
};

struct SensorStatus {
  std::string name;
  std::string status;
  double expected_rate_hz = 0.0;
  double measured_rate_hz = 0.0;
  double age_s = -1.0;
  std::uint64_t errors = 0;
  std::uint64_t drops = 0;
};

struct Status {
  std::int64_t stamp_ns = 0;
  std::string state;
  std::vector<std::string> faults;
  bool feedback_complete = false;  // zeusd has heard every report message; arm is refused before
  std::string commander_id;
  std::string commander_name;
  std::uint64_t commands_accepted = 0;
  std::uint64_t rejected_not_commander = 0;
  std::uint64_t rejected_stale = 0;
  std::uint64_t rejected_replayed = 0;
  std::uint64_t rejected_future = 0;
  std::uint64_t rejected_invalid = 0;
  std::uint64_t liveliness_lost = 0;
  std::uint64_t deadline_missed = 0;
  std::string last_rejection;
  std::uint64_t clamp_events = 0;
  double command_age_s = -1.0;
  double command_timeout_s = 0.0;
  std::vector<SensorStatus> sensors;
};

class Client {
 public:
  explicit Client(ClientConfig config = {});  // joins the DDS domain; throws DdsError
  ~Client();
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  // True once the daemon's command, request and reply endpoints are matched.
  bool wait_for_daemon(std::chrono::milliseconds timeout);
  // True once zeusd's status says it has heard every report message of the car: before that it
  // refuses to arm. A stack started together with zeusd waits here rather than retrying arm.
  bool wait_for_vehicle(std::chrono::milliseconds timeout);

  Reply arm() { return request(RequestKind::kArm); }
  Reply disarm() { return request(RequestKind::kDisarm); }
  Reply engage() { return request(RequestKind::kEngage); }
  Reply disengage() { return request(RequestKind::kDisengage); }
  Reply reset() { return request(RequestKind::kReset); }
  Reply estop() { return request(RequestKind::kEstop); }
  Reply request(RequestKind kind);  // blocks until the reply or reply_timeout

  // Stamps (now) and numbers (next sequence) the command, then sends it. False if not written.
  bool send(const Command& command);
  // Sends a wire command exactly as given (tools and tests: replays, stale stamps).
  bool send_wire(const interface::Command& command);
  std::uint64_t next_sequence() const;

  // Latest received (poll) ...
  std::optional<VehicleState> vehicle_state() const;
  std::optional<Status> status() const;
  // ... or a callback per sample (runs on a DDS thread: keep it short).
  void on_vehicle_state(std::function<void(const VehicleState&)> callback);
  void on_status(std::function<void(const Status&)> callback);

  // Sensor streams: with a callback, or without and then poll with stream.take(...).
  std::unique_ptr<Stream<interface::PointCloud2>> point_cloud(
      std::string_view lidar, Stream<interface::PointCloud2>::Callback cb = {});
  std::unique_ptr<Stream<interface::Image>> image(std::string_view camera,
                                                  Stream<interface::Image>::Callback cb = {});
  std::unique_ptr<Stream<interface::CompressedImage>> compressed_image(
      std::string_view camera, Stream<interface::CompressedImage>::Callback cb = {});
  std::unique_ptr<Stream<interface::NavSatFix>> gnss_fix(
      std::string_view receiver, Stream<interface::NavSatFix>::Callback cb = {});
  std::unique_ptr<Stream<interface::TwistWithCovarianceStamped>> gnss_velocity(
      std::string_view receiver, Stream<interface::TwistWithCovarianceStamped>::Callback cb = {});
  std::unique_ptr<Stream<interface::GnssHeading>> gnss_heading(
      std::string_view receiver, Stream<interface::GnssHeading>::Callback cb = {});
  std::unique_ptr<Stream<interface::Imu>> imu(std::string_view imu,
                                              Stream<interface::Imu>::Callback cb = {});

  const std::string& id() const;  // this client's participant GUID (what the daemon sees)
  dds_entity_t participant() const;
  const ClientConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace zeus::client
