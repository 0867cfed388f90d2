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
//
// Replies, supervisor status and vehicle state are taken from one participant only, the
// supervisor (zeusd) the client bound to (ClientConfig::supervisor_id says how it is chosen);
// any other participant writing those topics is ignored and reported (take_warnings()). The
// client also follows its own command lease: when zeusd's status or a reply shows it lost it
// (liveliness or lease timeout after a stall, another commander, or another supervisor
// publishing while the bound one is gone or silent for 1 s: a restarted zeusd, which granted no
// lease), lease_lost() says why and on_lease_lost() is called, instead of commands being
// rejected silently.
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
#include "zeus/interface/transforms.hpp"
#include "zeus/safety/command.hpp"
#include "zeus/safety/types.hpp"
#include "zeus/vehicle/gear.hpp"

namespace zeus::client {

// The supervisor's vocabulary: its modes and the requests it takes (names: safety::to_string,
// parse_mode, parse_request), and the car's gears (vehicle::to_string, parse_gear).
using safety::Mode;
using safety::Request;
using vehicle::Gear;

struct ClientConfig {
  std::string name = "client";  // shown in status as the commander's name
  interface::DdsConfig dds {
    interface::domain_from_env(), {}, interface::identity_from_env()
  };
  interface::LinkTiming timing {};
  std::chrono::milliseconds heartbeat_period{20};  // well inside timing.liveliness_lease_ns
  std::chrono::milliseconds reply_timeout{1000};
  // Which participant is the supervisor (zeusd):
  //  1. supervisor_id, its participant GUID (zeusd logs it as `started ... participant=`,
  //     `zeusctl status` shows it), if set;
  //  2. else whatever zeusd's local stop socket answers to "id" (supervisor_socket: a path,
  //     "auto" = interface::default_stop_socket(dds.domain_id), "" = do not ask): only a
  //     process allowed to open that socket (mode 0660) can answer, so on zeusd's machine this
  //     names the right one even when a forger was there first;
  //  3. else the first participant whose SupervisorStatus names itself (header.frame_id = its
  //     own GUID, as zeusd writes it). If that one disappears, the next such one is taken.
  std::string supervisor_id{};
  std::string supervisor_socket = "auto";
};

// A participant other than the supervisor that writes reply, status or vehicle state.
struct ForeignWriter {
  std::string participant;    // GUID
  std::string topic;          // e.g. rt/zeus/reply
  std::uint64_t ignored = 0;  // samples dropped so far (0: matched, nothing written yet)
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
  // The supervisor's mode after the request; nullopt when no reply came, or zeusd's reply
  // carried a mode code this client does not know (reported by take_warnings()).
  std::optional<Mode> mode;
  std::int64_t stamp_ns = 0;  // when zeusd answered (its wall clock)
  explicit operator bool() const { return accepted; }
};

struct VehicleState {
  std::int64_t stamp_ns = 0;
  double speed_mps = 0.0;
  double steer_rad = 0.0;
  double steer_rate_radps = 0.0;
  Gear gear = Gear::kNone;  // also for a code this client does not know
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

// What the car's vehicle profile can be commanded to do, as zeusd's status says.
struct Capabilities {
  std::string vehicle_profile{};     // the profile's name, e.g. "gm_global_a"
  bool gear_by_wire = false;         // Command::gear is carried out
  bool curvature_steering = false;   // Command::curvature_1pm is
  bool torque_longitudinal = false;  // Command::torque_nm is
};

// Why the car cannot carry out `command` ("gear: the vehicle profile gm_global_a has no gear
// command ..."), or nullopt if it can.
std::optional<std::string> unsupported(const Command& command, const Capabilities& car);

// zeusd's supervisor status. A status whose mode code this client does not know is not taken
// (reported by take_warnings()).
struct Status {
  std::int64_t stamp_ns = 0;
  Mode mode = Mode::kStandby;
  std::vector<std::string> faults;
  bool feedback_complete = false;  // zeusd has heard every report message; arm is refused before
  std::string commander_id;
  std::string commander_name;
  std::string commander_subject;  // the commander's authenticated identity (secured link)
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
  Capabilities capabilities;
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

  Reply arm() { return request(Request::kArm); }
  Reply disarm() { return request(Request::kDisarm); }
  Reply engage() { return request(Request::kEngage); }
  Reply disengage() { return request(Request::kDisengage); }
  Reply reset() { return request(Request::kReset); }
  Reply estop() { return request(Request::kEstop); }
  Reply request(Request kind);  // blocks until the reply or reply_timeout

  // Stamps (now) and numbers (next sequence) the command, then sends it. False if not written,
  // and without sending when zeusd's status says the car cannot carry it out (a gear on a car
  // that does not shift by wire, torque, curvature without the geometry): why_unsupported()
  // says why, at once, instead of zeusd refusing it a round trip later.
  bool send(const Command& command);
  // Why the car cannot carry out `command`, from the newest status; nullopt if it can or no
  // status has come yet.
  std::optional<std::string> why_unsupported(const Command& command) const;
  // Sends a wire command exactly as given (tools and tests: replays, stale stamps).
  bool send_wire(const interface::Command& command);
  std::uint64_t next_sequence() const;

  // Latest received (poll) ...
  std::optional<VehicleState> vehicle_state() const;
  std::optional<Status> status() const;
  // ... or a callback per sample (runs on a DDS thread: keep it short).
  void on_vehicle_state(std::function<void(const VehicleState&)> callback);
  void on_status(std::function<void(const Status&)> callback);

  // The sensors' mounting: the static transforms zeusd publishes on rt/tf_static (its
  // configuration's `transforms:`), taken from the supervisor only. Transient local, so they
  // arrive right after joining; empty until then (or when zeusd has none).
  std::vector<interface::StaticTransform> static_transforms() const;
  // True once the supervisor's static transforms have arrived.
  bool wait_for_static_transforms(std::chrono::milliseconds timeout);
  // T_target_source, the pose of frame `source` in frame `target` (p_target = T * p_source),
  // composed along zeusd's transforms and inverted where the chain goes down the tree, as tf2's
  // lookupTransform(target, source); nullopt when a frame is unknown or the two are not
  // connected.
  std::optional<interface::Transform> lookup_transform(std::string_view target,
                                                       std::string_view source) const;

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

  // The supervisor: its GUID ("" until bound) and how it was chosen ("supervisor_id",
  // "local socket <path>", "first status seen").
  std::string supervisor_id() const;
  std::string supervisor_source() const;
  // Other participants writing reply/status/state (ignored), now matched or seen writing.
  std::vector<ForeignWriter> foreign_writers() const;
  // Sentences for the user since the last call: another writer appeared, the supervisor
  // changed, the lease was lost. (At most 64 are kept.)
  std::vector<std::string> take_warnings();

  // Whether this client holds the command lease, as far as zeusd told it: set by an accepted
  // arm/engage, cleared by an accepted disarm (released) or a loss.
  bool holds_lease() const;
  // Why the lease was lost (zeusd's status shows another or no commander; a request refused
  // because someone else or nobody holds it), if it was since it was last acquired.
  std::optional<std::string> lease_lost() const;
  // Called once per loss, on a DDS thread (keep it short).
  void on_lease_lost(std::function<void(const std::string& why)> callback);

  // DDS Security (ClientConfig::dds.identity): this client's identity name ("" = unsecured),
  // whether its permissions let it command, and why not.
  const std::string& identity_name() const;
  bool can_command() const;
  const std::string& command_refusal() const;
  // Why discovery may have failed on a secured link: each peer Cyclone refused in this process
  // and the cause, one sentence each ("" when nothing was refused). Call it when
  // wait_for_daemon() times out.
  std::string security_diagnosis() const;

  const std::string& id() const;  // this client's participant GUID (what the daemon sees)
  dds_entity_t participant() const;
  const ClientConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace zeus::client
