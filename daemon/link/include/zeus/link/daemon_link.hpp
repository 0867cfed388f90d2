// The daemon side of the autonomy link, for zeusd: publishes vehicle state, supervisor status,
// sensor streams and the sensors' static transforms; receives commands and requests, passes them
// through the command authority, and queues what survives for the safety core.
//
// Threading: DDS delivers on Cyclone's listener threads; everything here is thread-safe.
// zeusd drains take_command()/take_requests() from its control step (set_input_callback() can
// wake it as soon as something arrives) and answers each request with reply().
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "zeus/hal/health.hpp"
#include "zeus/interface/dds_config.hpp"
#include "zeus/interface/messages.hpp"
#include "zeus/interface/qos.hpp"
#include "zeus/interface/transforms.hpp"
#include "zeus/link/command_adapter.hpp"
#include "zeus/link/command_authority.hpp"
#include "zeus/link/request_queue.hpp"
#include "zeus/safety/command.hpp"
#include "zeus/safety/types.hpp"

namespace zeus::link {

struct LinkConfig {
  interface::DdsConfig dds;
  interface::LinkTiming timing;
  AuthorityConfig authority;
  AdapterConfig adapter;
};

struct AuthorizedCommand {
  // stamp_ns = when received, on the monotonic clock; lease = the generation it was accepted
  // under (CommandAuthority)
  safety::Command command;
  std::string commander_id;
  std::int64_t sender_stamp_wall_ns = 0;
};

// What the link reports to zeusd (logs, watchdog input). Drained with take_events().
struct LinkEvent {
  enum class Kind : std::uint8_t {
    kCommandRejected,
    kRequestRejected,
    kLeaseAcquired,
    kLeaseLost,        // lease_end says why (detail: its text)
    kLivelinessLost,   // any client's liveliness (lease holder or not)
    kDeadlineMissed,   // the commander's command stream paused longer than the deadline
    kSecurityRefused,  // DDS Security refused a peer (detail: the cause, one sentence)
  };
  Kind kind;
  std::string participant;
  std::string detail;  // may quote what a remote participant sent: escape before printing
  std::int64_t mono_ns = 0;
  std::optional<LeaseEnd> lease_end;  // set for kLeaseLost only
  std::uint32_t repeats = 1;          // identical events in a row are one, counted
};
const char* to_string(LinkEvent::Kind kind);

// What zeusd knows for the status topic; the link adds the authority part.
struct StatusInputs {
  safety::Mode mode = safety::Mode::kStandby;
  std::vector<std::string> faults;
  bool feedback_complete = false;  // safety::Outputs::feedback_complete
  std::uint64_t clamp_events = 0;
  double command_age_s = -1.0;
  double command_timeout_s = 0.0;
  std::vector<hal::DriverHealth> sensors;
  std::int64_t now_mono_ns = 0;  // for sensor ages (DriverHealth stamps are monotonic)
};

struct LinkStats {
  AuthorityCounters authority;
  std::optional<Lease> lease;
  std::string last_rejection;
  std::uint64_t liveliness_lost = 0;  // every client, not only the holder
  std::uint64_t deadline_missed = 0;
  std::uint64_t requests = 0;
  std::uint64_t requests_dropped = 0;  // over a sender's rate or queue bound (RequestQueue)
  std::uint64_t dropped_events = 0;
};

// What one control step takes from the link, in one go (one lock): the lease in force is the
// one the command and requests were decided under.
struct LinkInputs {
  std::optional<AuthorizedCommand> command;  // the newest accepted since the last take
  std::vector<IncomingRequest> requests;     // stop requests first (RequestQueue::take)
  std::uint64_t lease = 0;                   // safety::Inputs::lease (0 = nobody holds it)
};

class DaemonLink {
 public:
  using Clock = std::function<Instant()>;  // default: steady_clock + CLOCK_REALTIME

  explicit DaemonLink(LinkConfig config, Clock clock = {});
  ~DaemonLink();
  DaemonLink(const DaemonLink&) = delete;
  DaemonLink& operator=(const DaemonLink&) = delete;

  // What was just queued: an accepted command, a request for the core, or an event (rejections,
  // liveliness, deadline). zeusd steps at once on the first two.
  enum class Input : std::uint8_t { kCommand, kRequest, kEvent };
  // Called from a DDS thread whenever something was queued; must be quick and thread-safe.
  void set_input_callback(std::function<void(Input)> callback);

  LinkInputs take_inputs(std::size_t max_requests);
  std::optional<AuthorizedCommand> take_command();  // the newest accepted one since last call
  std::vector<IncomingRequest> take_requests(std::size_t max = 64);
  std::vector<LinkEvent> take_events();
  void reply(const IncomingRequest& request, const safety::RequestReply& reply);
  // Refuse without asking the core (e.g. zeusd is shutting down).
  void refuse(const IncomingRequest& request, std::string_view reason, safety::Mode mode);

  void tick();  // expires a silent lease; call every control step

  void publish_vehicle_state(const interface::VehicleState& state);
  void publish_status(const StatusInputs& inputs);
  void publish_point_cloud(std::string_view lidar, const interface::PointCloud2& cloud);
  void publish_image(std::string_view camera, const interface::Image& image);
  void publish_compressed_image(std::string_view camera, const interface::CompressedImage& image);
  void publish_gnss_fix(std::string_view receiver, const interface::NavSatFix& fix);
  void publish_gnss_velocity(std::string_view receiver,
                             const interface::TwistWithCovarianceStamped& velocity);
  void publish_gnss_heading(std::string_view receiver, const interface::GnssHeading& heading);
  void publish_imu(std::string_view imu, const interface::Imu& imu_sample);
  // Whether a reader is matched on the topic now: the large sensor samples are built only for
  // someone. The sensor topics are best effort and volatile, so a sample not written while
  // nobody reads is never missed (a reader that appears gets the next one).
  bool point_cloud_read(std::string_view lidar);
  bool image_read(std::string_view camera);
  bool compressed_image_read(std::string_view camera);
  // All of them in one TFMessage on rt/tf_static, stamped `stamp_ns` (wall clock): the writer
  // keeps it for every reader that joins later (transient local), as ROS 2's static
  // broadcaster does. Publishing again replaces the set. False if Cyclone refused the write.
  bool publish_static_transforms(const std::vector<interface::StaticTransform>& transforms,
                                 std::int64_t stamp_ns);

  LinkStats stats() const;
  std::string participant_id() const;  // this daemon's GUID

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace zeus::link
