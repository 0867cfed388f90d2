// The ROS 2 message definitions (.msg text, the "ros2msg" schema encoding of MCAP and ROS 2
// bags) of the types zeus publishes, each with the definitions it depends on, so a recording
// names its types as ROS 2 tools and Foxglove know them (sensor_msgs/msg/PointCloud2, ...).
// Written from the IDL in idl/: the same fields in the same order (the CDR payload follows it);
// tests/mcap/ros2_schema_test.cpp compares each with the type the IDL compiles to.
#pragma once

#include <dds/dds.h>

#include <span>
#include <string_view>

namespace zeus::interface {

struct Ros2Type {
  std::string_view dds_type;    // the IDL type's name: "sensor_msgs::msg::dds_::PointCloud2_"
  std::string_view ros2_name;   // "sensor_msgs/msg/PointCloud2"
  std::string_view definition;  // .msg text, dependencies after "====...\nMSG: pkg/Name\n"
  const dds_topic_descriptor_t* descriptor;
};

// Every type a recording can carry, one per topic type (messages.hpp): the sensor streams,
// vehicle state, supervisor status, commands, requests, replies, heartbeats, ground truth and
// the static transforms.
std::span<const Ros2Type> ros2_types();
// The entry of a DDS type name, or nullptr.
const Ros2Type* find_ros2_type(std::string_view dds_type);

}  // namespace zeus::interface
