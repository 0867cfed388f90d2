// Client (this process) <-> the real daemon side of the link (link_peer daemon, a child
// process) over Cyclone DDS on loopback.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <set>
#include <thread>

#include "process.hpp"
#include "zeus/client/client.hpp"
#include "zeus/hal/clock.hpp"
#include "zeus/interface/endpoint.hpp"
#include "zeus/interface/text.hpp"
#include "zeus/interface/time.hpp"

namespace zeus::link::test {
namespace {

using namespace std::chrono_literals;
using client::Client;
using client::ClientConfig;

client::Command command(double steer_rad, double accel_mps2 = 0.0,
                        std::optional<client::Gear> gear = std::nullopt) {
  client::Command c;
  c.steer_rad = steer_rad;
  c.accel_mps2 = accel_mps2;
  c.gear = gear;
  return c;
}

ClientConfig config(const std::string& name) {
  ClientConfig c;
  c.name = name;
  c.dds.domain_id = test_domain();
  c.reply_timeout = 3s;
  return c;
}

// Waits until pred(status) holds on a received status, or the timeout.
template <class Pred>
std::optional<client::Status> wait_status(const Client& car, Pred pred,
                                          std::chrono::milliseconds timeout = 3s) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (auto s = car.status(); s && pred(*s)) return s;
    std::this_thread::sleep_for(10ms);
  }
  return car.status();
}

class LinkRoundTrip : public ::testing::Test {
 protected:
  void SetUp() override {
    daemon_ = std::make_unique<ChildProcess>(
        std::vector<std::string>{tests_bin("link_peer"), "daemon", "--sensors"});
    ASSERT_TRUE(daemon_->wait_for_line("READY", 10s)) << daemon_->history_text();
  }
  void drive(Client& car, int n, const client::Command& command) {
    for (int i = 0; i < n; ++i) {
      ASSERT_TRUE(car.send(command));
      std::this_thread::sleep_for(20ms);
    }
  }
  std::unique_ptr<ChildProcess> daemon_;
};

TEST_F(LinkRoundTrip, ArmEngageCommandStateDisengage) {
  Client car(config("planner"));
  ASSERT_TRUE(car.wait_for_daemon(10s));
  const auto arm = car.arm();
  ASSERT_TRUE(arm) << arm.reason << (arm.timed_out ? " (timed out)" : "");
  EXPECT_EQ(arm.state, "ARMED");
  const auto engage = car.engage();
  ASSERT_TRUE(engage) << engage.reason;
  EXPECT_EQ(engage.state, "ENGAGED");

  drive(car, 25, command(0.05, 1.0, client::Gear::kDrive));
  const auto line = daemon_->wait_for_line("COMMAND 25 ", 3s);
  ASSERT_TRUE(line) << daemon_->history_text();
  EXPECT_NE(line->find("steer=0.0500 accel=1.000 brake=0.000 gear=D"), std::string::npos) << *line;

  // The vehicle state (from the daemon) follows the commands.
  std::optional<client::VehicleState> state;
  for (int i = 0; i < 100; ++i) {
    state = car.vehicle_state();
    if (state && state->speed_mps > 0.1 && state->gear == client::Gear::kDrive) break;
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_TRUE(state);
  EXPECT_GT(state->speed_mps, 0.1);
  EXPECT_DOUBLE_EQ(state->steer_rad, 0.05);
  EXPECT_EQ(state->gear, client::Gear::kDrive);
  EXPECT_TRUE(state->bywire_enabled);

  const auto status = wait_status(car, [&](const client::Status& s) {
    return s.commander_id == car.id() && s.commands_accepted >= 25;
  });
  ASSERT_TRUE(status);
  EXPECT_EQ(status->commander_id, car.id());
  EXPECT_EQ(status->commander_name, "planner");
  EXPECT_EQ(status->state, "ENGAGED");
  ASSERT_EQ(status->sensors.size(), 1u);
  EXPECT_EQ(status->sensors[0].name, "lidar_top");
  EXPECT_NEAR(status->sensors[0].age_s, 0.03, 0.005);

  const auto disengage = car.disengage();
  ASSERT_TRUE(disengage) << disengage.reason;
  EXPECT_EQ(disengage.state, "SAFE_STOP");
}

TEST_F(LinkRoundTrip, RefusalSaysWhy) {
  Client car(config("early"));
  ASSERT_TRUE(car.wait_for_daemon(10s));
  const auto engage = car.engage();  // from STANDBY: no such edge in the transition table
  EXPECT_FALSE(engage);
  EXPECT_FALSE(engage.timed_out);
  EXPECT_EQ(engage.reason, "not allowed in the current mode");
  EXPECT_EQ(engage.state, "STANDBY");
}

TEST_F(LinkRoundTrip, SecondClientIsRejectedAndCounted) {
  Client first(config("first"));
  Client second(config("second"));
  ASSERT_TRUE(first.wait_for_daemon(10s));
  ASSERT_TRUE(second.wait_for_daemon(10s));
  const auto armed = first.arm();
  ASSERT_TRUE(armed) << "reason=\"" << armed.reason << "\" timed_out=" << armed.timed_out
                     << " state=" << armed.state << "\n"
                     << daemon_->history_text();
  const auto stolen = second.arm();
  EXPECT_FALSE(stolen);
  EXPECT_EQ(stolen.reason, "first holds the lease");
  EXPECT_FALSE(second.engage());
  ASSERT_TRUE(first.engage());

  drive(second, 3, command(0.3));
  ASSERT_TRUE(daemon_->wait_for_line("EVENT command rejected " + second.id(), 3s))
      << daemon_->history_text();
  const auto status =
      wait_status(first, [](const client::Status& s) { return s.rejected_not_commander >= 5; });
  ASSERT_TRUE(status);
  EXPECT_EQ(status->rejected_not_commander, 5u);  // arm + engage + 3 commands
  EXPECT_EQ(status->commander_id, first.id());
  EXPECT_NE(status->last_rejection.find("first"), std::string::npos) << status->last_rejection;
  // None of the second client's commands reached the safety core.
  for (const auto& l : daemon_->history()) EXPECT_EQ(l.find("steer=0.3000"), std::string::npos);

  // Stop-type requests are accepted from anyone.
  const auto estop = second.estop();
  EXPECT_TRUE(estop) << estop.reason;
}

TEST_F(LinkRoundTrip, ReplayedStaleAndFutureCommandsAreRejected) {
  Client car(config("replayer"));
  ASSERT_TRUE(car.wait_for_daemon(10s));
  ASSERT_TRUE(car.arm());
  ASSERT_TRUE(car.engage());
  interface::Command w {};
  interface::set_text(w.commander_name, std::string("replayer"));
  w.steer_mode = zeus_msgs_msg_Command_Constants_STEER_ANGLE;
  w.longitudinal_mode = zeus_msgs_msg_Command_Constants_LONGITUDINAL_ACCEL;
  w.gear = interface::kGearUnchanged;
  w.sequence_number = 100;
  w.header.stamp = interface::to_time(hal::realtime_ns());
  ASSERT_TRUE(car.send_wire(w));
  ASSERT_TRUE(daemon_->wait_for_line("COMMAND 100 ", 3s)) << daemon_->history_text();

  std::this_thread::sleep_for(30ms);  // keep-last-1 reliable: let each one through
  ASSERT_TRUE(car.send_wire(w));      // identical: a replay
  std::this_thread::sleep_for(30ms);
  w.sequence_number = 101;
  w.header.stamp = interface::to_time(hal::realtime_ns() - 500'000'000);
  ASSERT_TRUE(car.send_wire(w));  // half a second old
  std::this_thread::sleep_for(30ms);
  w.sequence_number = 102;
  w.header.stamp = interface::to_time(hal::realtime_ns() + 1'000'000'000);
  ASSERT_TRUE(car.send_wire(w));  // from the future
  std::this_thread::sleep_for(30ms);
  w.sequence_number = 103;
  w.steer_rad = std::numeric_limits<double>::quiet_NaN();
  w.header.stamp = interface::to_time(hal::realtime_ns());
  ASSERT_TRUE(car.send_wire(w));  // garbage

  const auto status = wait_status(car, [](const client::Status& s) {
    return s.rejected_replayed + s.rejected_stale + s.rejected_future + s.rejected_invalid >= 4;
  });
  ASSERT_TRUE(status);
  EXPECT_EQ(status->rejected_replayed, 1u);
  EXPECT_EQ(status->rejected_stale, 1u);
  EXPECT_EQ(status->rejected_future, 1u);
  EXPECT_EQ(status->rejected_invalid, 1u);
  EXPECT_NE(status->last_rejection.find("steer_rad=nan"), std::string::npos)
      << status->last_rejection;
  EXPECT_EQ(status->commands_accepted, 1u);
  ASSERT_TRUE(daemon_->wait_for_line("EVENT command rejected", 1s));
  for (const auto& l : daemon_->history()) {
    EXPECT_EQ(l.find("COMMAND 101"), std::string::npos);
    EXPECT_EQ(l.find("COMMAND 102"), std::string::npos);
    EXPECT_EQ(l.find("COMMAND 103"), std::string::npos);
  }
}

TEST_F(LinkRoundTrip, SensorStreamsArriveFieldForField) {
  Client car(config("perception"));
  std::atomic<int> clouds{0}, images{0}, jpegs{0}, fixes{0}, velocities{0}, headings{0}, imus{0};
  std::atomic<bool> cloud_ok{false}, image_ok{false}, fix_ok{false}, imu_ok{false};
  auto cloud_stream = car.point_cloud("top", [&](const interface::PointCloud2& c) {
    bool ok = c.width == 4 && c.height == 2 && c.point_step == 16 && c.fields._length == 4 &&
              std::string(c.fields._buffer[3].name) == "intensity" &&
              c.fields._buffer[3].offset == 12 && c.data._length == 128 &&
              std::string(c.header.frame_id) == "sensor";
    for (std::uint32_t i = 1; ok && i < c.data._length; ++i) {
      ok = c.data._buffer[i] == static_cast<std::uint8_t>(c.data._buffer[0] + i);
    }
    cloud_ok = ok;
    ++clouds;
  });
  auto image_stream = car.image("front", [&](const interface::Image& im) {
    image_ok = im.width == 4 && im.height == 3 && std::string(im.encoding) == "rgb8" &&
               im.step == 12 && im.data._length == 36 && im.data._buffer[35] == 7;
    ++images;
  });
  auto jpeg_stream = car.compressed_image("front", [&](const interface::CompressedImage& im) {
    if (std::string(im.format) == "jpeg" && im.data._length == 4) ++jpegs;
  });
  auto fix_stream = car.gnss_fix("main", [&](const interface::NavSatFix& f) {
    fix_ok = f.latitude == 43.6629 && f.position_covariance[8] == 1.0 && f.status.status == 0 &&
             f.position_covariance_type == 2;
    ++fixes;
  });
  auto vel_stream = car.gnss_velocity("main", [&](const interface::TwistWithCovarianceStamped& v) {
    if (v.twist.twist.linear.x == 1.5 && v.twist.covariance[0] == 0.01) ++velocities;
  });
  auto heading_stream = car.gnss_heading("main", [&](const interface::GnssHeading& h) {
    if (h.valid && h.heading_rad == 1.25) ++headings;
  });
  // This one is polled instead of called back.
  auto imu_stream = car.imu("main");
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (std::chrono::steady_clock::now() < deadline &&
         (clouds < 3 || images < 3 || jpegs < 3 || fixes < 3 || velocities < 3 || headings < 3 ||
          imus < 3)) {
    imus += imu_stream->take([&](const interface::Imu& m) {
      imu_ok = m.orientation.w == 1.0 && m.linear_acceleration.z == 9.81;
    });
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_GE(clouds, 3);
  EXPECT_GE(images, 3);
  EXPECT_GE(jpegs, 3);
  EXPECT_GE(fixes, 3);
  EXPECT_GE(velocities, 3);
  EXPECT_GE(headings, 3);
  EXPECT_GE(imus, 3);
  EXPECT_TRUE(cloud_ok);
  EXPECT_TRUE(image_ok);
  EXPECT_TRUE(fix_ok);
  EXPECT_TRUE(imu_ok);
}

// What a ROS 2 node would discover: read the daemon's writers from DDS's built-in topic.
TEST_F(LinkRoundTrip, RemoteEndpointsCarryRos2Names) {
  Client car(config("inspector"));
  auto cloud_stream = car.point_cloud("top");  // keeps the cloud writer matched & announced
  const dds_entity_t reader =
      dds_create_reader(car.participant(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  ASSERT_GT(reader, 0);
  std::set<std::pair<std::string, std::string>> seen;
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  const std::pair<std::string, std::string> cloud{"rt/zeus/lidar/top/points",
                                                  "sensor_msgs::msg::dds_::PointCloud2_"};
  const std::pair<std::string, std::string> state{"rt/zeus/vehicle/state",
                                                  "zeus_msgs::msg::dds_::VehicleState_"};
  const std::pair<std::string, std::string> fix{"rt/zeus/gnss/main/fix",
                                                "sensor_msgs::msg::dds_::NavSatFix_"};
  while (std::chrono::steady_clock::now() < deadline &&
         !(seen.contains(cloud) && seen.contains(state) && seen.contains(fix))) {
    // Take (not read): with more than a batch of endpoints on the domain (participants of
    // earlier tests linger until their lease ends) a read would return the same first ones.
    void* samples[32] = {};
    dds_sample_info_t infos[32];
    const int n = dds_take(reader, samples, infos, 32, 32);
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto* ep = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
      seen.emplace(ep->topic_name, ep->type_name);
    }
    if (n > 0) dds_return_loan(reader, samples, n);
    std::this_thread::sleep_for(20ms);
  }
  dds_delete(reader);
  EXPECT_TRUE(seen.contains(cloud));
  EXPECT_TRUE(seen.contains(state));
  EXPECT_TRUE(seen.contains(fix));
}

}  // namespace
}  // namespace zeus::link::test
