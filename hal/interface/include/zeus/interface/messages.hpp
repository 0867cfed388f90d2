// The generated IDL types (Cyclone DDS C API) under C++ names, plus a trait that ties each type to
// its topic descriptor. The structs are the wire types themselves: no conversion layer, so a
// 2 MB point cloud is serialized straight from the caller's buffer.
#pragma once

#include <dds/dds.h>

#include <cstddef>
#include <cstdint>
#include <span>

#include "ros2_common.h"
#include "sensor_msgs.h"
#include "tf2_msgs.h"
#include "zeus_msgs.h"

namespace zeus::interface {

using Time = builtin_interfaces_msg_dds__Time_;
using Header = std_msgs_msg_dds__Header_;
using Vector3 = geometry_msgs_msg_dds__Vector3_;
using Quaternion = geometry_msgs_msg_dds__Quaternion_;
using TwistWithCovarianceStamped = geometry_msgs_msg_dds__TwistWithCovarianceStamped_;
using TransformStamped = geometry_msgs_msg_dds__TransformStamped_;
using TFMessage = tf2_msgs_msg_dds__TFMessage_;
using PointField = sensor_msgs_msg_dds__PointField_;
using PointCloud2 = sensor_msgs_msg_dds__PointCloud2_;
using Image = sensor_msgs_msg_dds__Image_;
using CompressedImage = sensor_msgs_msg_dds__CompressedImage_;
using NavSatFix = sensor_msgs_msg_dds__NavSatFix_;
using Imu = sensor_msgs_msg_dds__Imu_;
using VehicleState = zeus_msgs_msg_dds__VehicleState_;
using SensorStatus = zeus_msgs_msg_dds__SensorStatus_;
using SupervisorStatus = zeus_msgs_msg_dds__SupervisorStatus_;
using Command = zeus_msgs_msg_dds__Command_;
using Request = zeus_msgs_msg_dds__Request_;
using Reply = zeus_msgs_msg_dds__Reply_;
using Heartbeat = zeus_msgs_msg_dds__Heartbeat_;
using GnssHeading = zeus_msgs_msg_dds__GnssHeading_;
using GroundTruth = zeus_msgs_msg_dds__GroundTruth_;
using GroundTruthActor = zeus_msgs_msg_dds__GroundTruthActor_;
using GroundTruthLight = zeus_msgs_msg_dds__GroundTruthLight_;

// Command.gear: keep the current gear (the other codes are Gear_Constants).
inline constexpr std::uint8_t kGearUnchanged = zeus_msgs_msg_Command_Constants_GEAR_UNCHANGED;

template <class T>
struct TypeSupport;

// Every type published on a topic, (C++ name, generated C name): the TypeSupport traits and
// topic_descriptors() are made from this one list.
#define ZEUS_INTERFACE_TOPIC_TYPES(X)                                               \
  X(TwistWithCovarianceStamped, geometry_msgs_msg_dds__TwistWithCovarianceStamped_) \
  X(PointCloud2, sensor_msgs_msg_dds__PointCloud2_)                                 \
  X(Image, sensor_msgs_msg_dds__Image_)                                             \
  X(CompressedImage, sensor_msgs_msg_dds__CompressedImage_)                         \
  X(NavSatFix, sensor_msgs_msg_dds__NavSatFix_)                                     \
  X(Imu, sensor_msgs_msg_dds__Imu_)                                                 \
  X(VehicleState, zeus_msgs_msg_dds__VehicleState_)                                 \
  X(SupervisorStatus, zeus_msgs_msg_dds__SupervisorStatus_)                         \
  X(Command, zeus_msgs_msg_dds__Command_)                                           \
  X(Request, zeus_msgs_msg_dds__Request_)                                           \
  X(Reply, zeus_msgs_msg_dds__Reply_)                                               \
  X(Heartbeat, zeus_msgs_msg_dds__Heartbeat_)                                       \
  X(GnssHeading, zeus_msgs_msg_dds__GnssHeading_)                                   \
  X(GroundTruth, zeus_msgs_msg_dds__GroundTruth_)                                   \
  X(TFMessage, tf2_msgs_msg_dds__TFMessage_)

#define ZEUS_INTERFACE_TYPE(CPP, C)                                         \
  template <>                                                               \
  struct TypeSupport<CPP> {                                                 \
    static const dds_topic_descriptor_t* descriptor() { return &C##_desc; } \
    static const char* type_name() { return C##_desc.m_typename; }          \
  };
ZEUS_INTERFACE_TOPIC_TYPES(ZEUS_INTERFACE_TYPE)
#undef ZEUS_INTERFACE_TYPE

// The descriptors of every topic type, in the list's order.
inline std::span<const dds_topic_descriptor_t* const> topic_descriptors() {
#define ZEUS_INTERFACE_DESCRIPTOR(CPP, C) &C##_desc,
  static const dds_topic_descriptor_t* const kAll[] = {
      ZEUS_INTERFACE_TOPIC_TYPES(ZEUS_INTERFACE_DESCRIPTOR)};
#undef ZEUS_INTERFACE_DESCRIPTOR
  return kAll;
}
#undef ZEUS_INTERFACE_TOPIC_TYPES

// Point a sequence field at a caller-owned buffer for publishing, without copying (the buffer
// must outlive the write call; Cyclone never frees it because _release is false).
template <class Seq, class T>
void borrow(Seq& seq, T* data, std::size_t count) {
  seq._buffer = data;
  seq._length = static_cast<std::uint32_t>(count);
  seq._maximum = static_cast<std::uint32_t>(count);
  seq._release = false;
}

}  // namespace zeus::interface
