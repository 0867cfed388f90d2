#include "zeus/interface/ros2_schemas.hpp"

#include "zeus/interface/messages.hpp"

namespace zeus::interface {
namespace {

#define ZEUS_MSG_SEPARATOR \
  "================================================================================\n"
#define ZEUS_DEP(name, text) ZEUS_MSG_SEPARATOR "MSG: " name "\n" text

#define ZEUS_TIME ZEUS_DEP("builtin_interfaces/Time", "int32 sec\nuint32 nanosec\n")
#define ZEUS_HEADER \
  ZEUS_DEP("std_msgs/Header", "builtin_interfaces/Time stamp\nstring frame_id\n") ZEUS_TIME
#define ZEUS_OWN_HEADER \
  ZEUS_DEP("zeus_msgs/Header", "builtin_interfaces/Time stamp\nstring<=64 frame_id\n") ZEUS_TIME
#define ZEUS_VECTOR3 ZEUS_DEP("geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z\n")

constexpr std::string_view kPointCloud2 =
    "std_msgs/Header header\nuint32 height\nuint32 width\nPointField[] fields\n"
    "bool is_bigendian\nuint32 point_step\nuint32 row_step\nuint8[] data\nbool "
    "is_dense\n" ZEUS_HEADER ZEUS_DEP(
        "sensor_msgs/PointField",
        "uint8 INT8=1\nuint8 UINT8=2\nuint8 INT16=3\nuint8 UINT16=4\n"
        "uint8 INT32=5\nuint8 UINT32=6\nuint8 FLOAT32=7\nuint8 FLOAT64=8\n"
        "string name\nuint32 offset\nuint8 datatype\nuint32 count\n");

constexpr std::string_view kImage =
    "std_msgs/Header header\nuint32 height\nuint32 width\nstring encoding\nuint8 is_bigendian\n"
    "uint32 step\nuint8[] data\n" ZEUS_HEADER;

constexpr std::string_view kCompressedImage =
    "std_msgs/Header header\nstring format\nuint8[] data\n" ZEUS_HEADER;

constexpr std::string_view kNavSatFix =
    "uint8 COVARIANCE_TYPE_UNKNOWN=0\nuint8 COVARIANCE_TYPE_APPROXIMATED=1\n"
    "uint8 COVARIANCE_TYPE_DIAGONAL_KNOWN=2\nuint8 COVARIANCE_TYPE_KNOWN=3\n"
    "std_msgs/Header header\nNavSatStatus status\nfloat64 latitude\nfloat64 longitude\n"
    "float64 altitude\nfloat64[9] position_covariance\nuint8 position_covariance_type\n" ZEUS_HEADER
        ZEUS_DEP("sensor_msgs/NavSatStatus",
                 "int8 STATUS_NO_FIX=-1\nint8 STATUS_FIX=0\nint8 STATUS_SBAS_FIX=1\n"
                 "int8 STATUS_GBAS_FIX=2\nuint16 SERVICE_GPS=1\n"
                 "uint16 SERVICE_GLONASS=2\nuint16 SERVICE_COMPASS=4\n"
                 "uint16 SERVICE_GALILEO=8\nint8 status\nuint16 service\n");

constexpr std::string_view kImu =
    "std_msgs/Header header\ngeometry_msgs/Quaternion orientation\n"
    "float64[9] orientation_covariance\ngeometry_msgs/Vector3 angular_velocity\n"
    "float64[9] angular_velocity_covariance\ngeometry_msgs/Vector3 linear_acceleration\n"
    "float64[9] linear_acceleration_covariance\n" ZEUS_HEADER ZEUS_DEP(
        "geometry_msgs/Quaternion", "float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n") ZEUS_VECTOR3;

constexpr std::string_view kTwistWithCovarianceStamped =
    "std_msgs/Header header\ngeometry_msgs/TwistWithCovariance twist\n" ZEUS_HEADER ZEUS_DEP(
        "geometry_msgs/TwistWithCovariance", "geometry_msgs/Twist twist\nfloat64[36] covariance\n")
        ZEUS_DEP("geometry_msgs/Twist",
                 "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n") ZEUS_VECTOR3;

constexpr std::string_view kGnssHeading =
    "std_msgs/Header header\nfloat64 heading_rad\nfloat64 heading_variance_rad2\n"
    "float64 pitch_rad\nfloat64 baseline_m\nbool valid\n" ZEUS_HEADER;

constexpr std::string_view kVehicleState =
    "zeus_msgs/Header header\nfloat64 speed_mps\nfloat64 steer_rad\nfloat64 steer_rate_radps\n"
    "uint8 gear\nfloat64 throttle_fraction\nfloat64 brake_fraction\n"
    "float64[4] wheel_speed_mps\nbool bywire_enabled\nbool bywire_fault\n"
    "bool driver_override\n" ZEUS_OWN_HEADER;

constexpr std::string_view kSupervisorStatus =
    "zeus_msgs/Header header\nuint8 mode\nstring<=32[<=32] faults\nbool feedback_complete\n"
    "string<=32 commander_id\nstring<=64 commander_name\nstring<=64 commander_subject\n"
    "uint64 commands_accepted\n"
    "uint64 rejected_not_commander\nuint64 rejected_stale\nuint64 rejected_replayed\n"
    "uint64 rejected_future\nuint64 rejected_invalid\nuint64 liveliness_lost\n"
    "uint64 deadline_missed\nstring<=256 last_rejection\nuint64 clamp_events\n"
    "float64 command_age_s\nfloat64 command_timeout_s\nSensorStatus[<=32] sensors\n"
    "string<=64 vehicle_profile\nbool gear_by_wire\nbool curvature_steering\n"
    "bool torque_longitudinal\n" ZEUS_OWN_HEADER ZEUS_DEP(
        "zeus_msgs/SensorStatus",
        "string<=64 name\nstring<=16 status\nfloat64 expected_rate_hz\n"
        "float64 measured_rate_hz\nfloat64 age_s\nuint64 errors\nuint64 drops\n");

// What clients send and zeusd answers: a recording shows what was commanded beside the frames
// zeusd sent for it.
constexpr std::string_view kCommand =
    "uint8 STEER_ANGLE=0\nuint8 STEER_CURVATURE=1\nuint8 LONGITUDINAL_ACCEL=0\n"
    "uint8 LONGITUDINAL_TORQUE=1\nuint8 GEAR_UNCHANGED=255\n"
    "zeus_msgs/Header header\nstring<=64 commander_name\nuint64 sequence_number\n"
    "uint8 steer_mode\nfloat64 steer_rad\nfloat64 curvature_1pm\nuint8 longitudinal_mode\n"
    "float64 accel_mps2\nfloat64 torque_nm\nfloat64 brake_fraction\nuint8 gear\n" ZEUS_OWN_HEADER;

constexpr std::string_view kRequest =
    "zeus_msgs/Header header\nstring<=64 commander_name\nuint64 request_id\nuint8 "
    "kind\n" ZEUS_OWN_HEADER;

constexpr std::string_view kReply =
    "zeus_msgs/Header header\nstring<=32 client_id\nuint64 request_id\nuint8 kind\n"
    "bool accepted\nstring<=256 reason\nuint8 mode\n" ZEUS_OWN_HEADER;

constexpr std::string_view kHeartbeat =
    "zeus_msgs/Header header\nstring<=64 commander_name\nuint64 sequence_number\n" ZEUS_OWN_HEADER;

// The sensors' mounting, as tf2's static broadcaster publishes it (rt/tf_static).
constexpr std::string_view kTFMessage = "geometry_msgs/TransformStamped[] transforms\n" ZEUS_DEP(
    "geometry_msgs/TransformStamped",
    "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform\n")
    ZEUS_HEADER ZEUS_DEP("geometry_msgs/Transform",
                         "geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation\n")
        ZEUS_VECTOR3 ZEUS_DEP("geometry_msgs/Quaternion",
                              "float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n");

// The world simulator's ground truth (evaluation only).
constexpr std::string_view kGroundTruth =
    "zeus_msgs/Header header\nfloat64 x_m\nfloat64 y_m\nfloat64 yaw_rad\nfloat64 speed_mps\n"
    "float64 yaw_rate_radps\nGroundTruthActor[<=256] actors\nGroundTruthLight[<=128] "
    "lights\n" ZEUS_OWN_HEADER ZEUS_DEP(
        "zeus_msgs/GroundTruthActor",
        "string<=64 name\nstring<=16 kind\nfloat64 x_m\nfloat64 y_m\n"
        "float64 yaw_rad\nfloat64 vx_mps\nfloat64 vy_mps\n"
        "float64 length_m\nfloat64 width_m\n")
        ZEUS_DEP("zeus_msgs/GroundTruthLight",
                 "uint8 DARK=0\nuint8 RED=1\nuint8 YELLOW=2\nuint8 GREEN=3\n"
                 "int64 node_id\nfloat64 x_m\nfloat64 y_m\nuint8 colour\n");

#define ZEUS_ROS2_TYPE(CPP, ROS2, TEXT)                                       \
  Ros2Type {                                                                  \
    TypeSupport<CPP>::type_name(), ROS2, TEXT, TypeSupport<CPP>::descriptor() \
  }

const Ros2Type kTypes[] = {
    ZEUS_ROS2_TYPE(PointCloud2, "sensor_msgs/msg/PointCloud2", kPointCloud2),
    ZEUS_ROS2_TYPE(Image, "sensor_msgs/msg/Image", kImage),
    ZEUS_ROS2_TYPE(CompressedImage, "sensor_msgs/msg/CompressedImage", kCompressedImage),
    ZEUS_ROS2_TYPE(NavSatFix, "sensor_msgs/msg/NavSatFix", kNavSatFix),
    ZEUS_ROS2_TYPE(Imu, "sensor_msgs/msg/Imu", kImu),
    ZEUS_ROS2_TYPE(TwistWithCovarianceStamped, "geometry_msgs/msg/TwistWithCovarianceStamped",
                   kTwistWithCovarianceStamped),
    ZEUS_ROS2_TYPE(GnssHeading, "zeus_msgs/msg/GnssHeading", kGnssHeading),
    ZEUS_ROS2_TYPE(VehicleState, "zeus_msgs/msg/VehicleState", kVehicleState),
    ZEUS_ROS2_TYPE(SupervisorStatus, "zeus_msgs/msg/SupervisorStatus", kSupervisorStatus),
    ZEUS_ROS2_TYPE(Command, "zeus_msgs/msg/Command", kCommand),
    ZEUS_ROS2_TYPE(Request, "zeus_msgs/msg/Request", kRequest),
    ZEUS_ROS2_TYPE(Reply, "zeus_msgs/msg/Reply", kReply),
    ZEUS_ROS2_TYPE(Heartbeat, "zeus_msgs/msg/Heartbeat", kHeartbeat),
    ZEUS_ROS2_TYPE(GroundTruth, "zeus_msgs/msg/GroundTruth", kGroundTruth),
    ZEUS_ROS2_TYPE(TFMessage, "tf2_msgs/msg/TFMessage", kTFMessage),
};

}  // namespace

std::span<const Ros2Type> ros2_types() {
  return kTypes;
}

const Ros2Type* find_ros2_type(std::string_view dds_type) {
  for (const Ros2Type& t : kTypes)
    if (t.dds_type == dds_type) return &t;
  return nullptr;
}

}  // namespace zeus::interface
