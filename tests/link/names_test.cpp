// The names a ROS 2 node (rmw_cyclonedds) would look for, and the loopback-only default config.
#include "zeus/interface/names.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

#include "zeus/interface/dds_config.hpp"
#include "zeus/interface/messages.hpp"
#include "zeus/interface/time.hpp"
#include "zeus/interface/topics.hpp"

namespace zeus::interface {
namespace {

TEST(InterfaceNames, Ros2TypeNames) {
  EXPECT_STREQ(TypeSupport<PointCloud2>::type_name(), "sensor_msgs::msg::dds_::PointCloud2_");
  EXPECT_STREQ(TypeSupport<Image>::type_name(), "sensor_msgs::msg::dds_::Image_");
  EXPECT_STREQ(TypeSupport<CompressedImage>::type_name(),
               "sensor_msgs::msg::dds_::CompressedImage_");
  EXPECT_STREQ(TypeSupport<NavSatFix>::type_name(), "sensor_msgs::msg::dds_::NavSatFix_");
  EXPECT_STREQ(TypeSupport<Imu>::type_name(), "sensor_msgs::msg::dds_::Imu_");
  EXPECT_STREQ(TypeSupport<TwistWithCovarianceStamped>::type_name(),
               "geometry_msgs::msg::dds_::TwistWithCovarianceStamped_");
  EXPECT_STREQ(std_msgs_msg_dds__Header__desc.m_typename, "std_msgs::msg::dds_::Header_");
  EXPECT_STREQ(builtin_interfaces_msg_dds__Time__desc.m_typename,
               "builtin_interfaces::msg::dds_::Time_");
  EXPECT_STREQ(sensor_msgs_msg_dds__PointField__desc.m_typename,
               "sensor_msgs::msg::dds_::PointField_");
}

TEST(InterfaceNames, ZeusTypeNames) {
  EXPECT_STREQ(TypeSupport<VehicleState>::type_name(), "zeus_msgs::msg::dds_::VehicleState_");
  EXPECT_STREQ(TypeSupport<SupervisorStatus>::type_name(),
               "zeus_msgs::msg::dds_::SupervisorStatus_");
  EXPECT_STREQ(TypeSupport<Command>::type_name(), "zeus_msgs::msg::dds_::Command_");
  EXPECT_STREQ(TypeSupport<Request>::type_name(), "zeus_msgs::msg::dds_::Request_");
  EXPECT_STREQ(TypeSupport<Reply>::type_name(), "zeus_msgs::msg::dds_::Reply_");
  EXPECT_STREQ(TypeSupport<Heartbeat>::type_name(), "zeus_msgs::msg::dds_::Heartbeat_");
  EXPECT_STREQ(TypeSupport<GnssHeading>::type_name(), "zeus_msgs::msg::dds_::GnssHeading_");
}

TEST(InterfaceNames, Ros2FieldLayoutAndConstants) {
  // Field order and types as in ROS 2 sensor_msgs (a reordering would break ROS 2 readers).
  EXPECT_EQ(offsetof(PointCloud2, header), 0u);
  EXPECT_LT(offsetof(PointCloud2, height), offsetof(PointCloud2, width));
  EXPECT_LT(offsetof(PointCloud2, row_step), offsetof(PointCloud2, data));
  EXPECT_LT(offsetof(PointCloud2, data), offsetof(PointCloud2, is_dense));
  EXPECT_EQ(sizeof(NavSatFix{}.position_covariance) / sizeof(double), 9u);
  EXPECT_EQ(sizeof(Imu{}.linear_acceleration_covariance) / sizeof(double), 9u);
  EXPECT_EQ(sensor_msgs_msg_PointField_Constants_FLOAT32, 7);
  EXPECT_EQ(sensor_msgs_msg_PointField_Constants_FLOAT64, 8);
  EXPECT_EQ(sensor_msgs_msg_NavSatStatus_Constants_STATUS_NO_FIX, -1);
  EXPECT_EQ(sensor_msgs_msg_NavSatStatus_Constants_SERVICE_GALILEO, 8);
  EXPECT_EQ(sensor_msgs_msg_NavSatFix_Constants_COVARIANCE_TYPE_KNOWN, 3);
}

TEST(InterfaceNames, TopicNames) {
  EXPECT_STREQ(topics::kVehicleState, "rt/zeus/vehicle/state");
  EXPECT_STREQ(topics::kSupervisorStatus, "rt/zeus/supervisor/status");
  EXPECT_STREQ(topics::kCommand, "rt/zeus/command");
  EXPECT_STREQ(topics::kRequest, "rt/zeus/request");
  EXPECT_STREQ(topics::kReply, "rt/zeus/reply");
  EXPECT_STREQ(topics::kHeartbeat, "rt/zeus/heartbeat");
  EXPECT_EQ(topics::point_cloud("top"), "rt/zeus/lidar/top/points");
  EXPECT_EQ(topics::image_raw("front"), "rt/zeus/camera/front/image_raw");
  EXPECT_EQ(topics::image_compressed("front"), "rt/zeus/camera/front/image_raw/compressed");
  EXPECT_EQ(topics::gnss_fix("main"), "rt/zeus/gnss/main/fix");
  EXPECT_EQ(topics::gnss_velocity("main"), "rt/zeus/gnss/main/velocity");
  EXPECT_EQ(topics::gnss_heading("main"), "rt/zeus/gnss/main/heading");
  EXPECT_EQ(topics::imu("main"), "rt/zeus/imu/main/data");
}

TEST(InterfaceNames, BadDeviceNamesAreRefusedWithTheName) {
  for (const char* bad : {"", "Front", "1cam", "cam/../x", "a b"}) {
    try {
      topics::image_raw(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("'") + bad + "'"), std::string::npos)
          << e.what();
    }
  }
}

TEST(InterfaceConfig, LoopbackDefaultNeverUsesOtherInterfacesOrMulticast) {
  const std::string xml = loopback_config_xml();
  EXPECT_NE(xml.find("<NetworkInterface name=\"lo\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_NE(xml.find("<Peer Address=\"127.0.0.1\"/>"), std::string::npos);
  EXPECT_NE(xml.find("SocketReceiveBufferSize"), std::string::npos);
  EXPECT_EQ(xml.find("eth"), std::string::npos);
  // Room for every process of a host (with 24, 22 idle participants kept zeusctl out).
  EXPECT_NE(xml.find("<MaxAutoParticipantIndex>119</MaxAutoParticipantIndex>"), std::string::npos);
}

// Cyclone treats a socket buffer `min` as a requirement: participant creation fails when the
// kernel's rmem_max grants less. The wish goes in `max`, so the default starts on any kernel.
TEST(InterfaceConfig, SocketBuffersAreAWishNotARequirement) {
  for (const std::string& xml :
       {loopback_config_xml(), two_host_config_xml("eth1", {"192.168.10.2"})}) {
    EXPECT_NE(xml.find("<SocketReceiveBufferSize min=\"default\" max="), std::string::npos) << xml;
    EXPECT_NE(xml.find("<SocketSendBufferSize min=\"default\" max="), std::string::npos) << xml;
  }
}

TEST(InterfaceConfig, TwoHostConfigNamesInterfaceAndPeers) {
  const std::string xml = two_host_config_xml("eth1", {"192.168.10.2", "192.168.10.3"});
  EXPECT_NE(xml.find("<NetworkInterface name=\"eth1\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<Peer Address=\"192.168.10.2\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<Peer Address=\"192.168.10.3\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
}

TEST(InterfaceConfig, DomainFromEnvironment) {
  setenv("ZEUS_DDS_DOMAIN", "17", 1);
  EXPECT_EQ(domain_from_env(), 17u);
  setenv("ZEUS_DDS_DOMAIN", "17x", 1);
  EXPECT_THROW(domain_from_env(), std::invalid_argument);
  setenv("ZEUS_DDS_DOMAIN", "231", 1);
  EXPECT_THROW(domain_from_env(), std::invalid_argument);
  unsetenv("ZEUS_DDS_DOMAIN");
  EXPECT_EQ(domain_from_env(5), 5u);
}

TEST(InterfaceNames, GearAndRequestNames) {
  EXPECT_EQ(gear_from_string("D"), Gear::kDrive);
  EXPECT_EQ(gear_from_string("reverse"), Gear::kReverse);
  EXPECT_EQ(gear_from_string("x"), std::nullopt);
  EXPECT_STREQ(to_string(Gear::kPark), "P");
  EXPECT_STREQ(to_string(RequestKind::kEstop), "estop");
  EXPECT_EQ(request_kind_from_code(0), std::nullopt);
  EXPECT_EQ(request_kind_from_code(7), std::nullopt);
  dds_guid_t guid{};
  guid.v[0] = 0xab;
  guid.v[15] = 0x01;
  EXPECT_EQ(to_string(guid), "ab000000000000000000000000000001");
}

TEST(InterfaceTime, StampRoundTrip) {
  for (std::int64_t ns : {0LL, 1LL, 999'999'999LL, 1'700'000'000'123'456'789LL, -1LL}) {
    const Time t = to_time(ns);
    EXPECT_LT(t.nanosec, 1'000'000'000u);
    EXPECT_EQ(to_ns(t), ns);
  }
}

}  // namespace
}  // namespace zeus::interface
