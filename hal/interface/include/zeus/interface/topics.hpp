// Topic names, in ROS 2's DDS spelling: ROS topic /zeus/x is DDS topic rt/zeus/x.
// Sensors are per device so a car with two cameras publishes two streams.
#pragma once

#include <string>
#include <string_view>

namespace zeus::interface::topics {

inline constexpr const char* kVehicleState = "rt/zeus/vehicle/state";
inline constexpr const char* kSupervisorStatus = "rt/zeus/supervisor/status";
inline constexpr const char* kCommand = "rt/zeus/command";
inline constexpr const char* kRequest = "rt/zeus/request";
inline constexpr const char* kReply = "rt/zeus/reply";
inline constexpr const char* kHeartbeat = "rt/zeus/heartbeat";
// The sensors' mounting as ROS 2's static transforms (tf2_msgs/TFMessage): ROS's own topic name,
// so tf2 listeners on the domain read zeusd's frames.
inline constexpr const char* kTfStatic = "rt/tf_static";
// The world simulator's ground truth, for evaluation only: never an input for driving.
inline constexpr const char* kEvalGroundTruth = "rt/zeus/eval/ground_truth";

// Device names follow ROS name rules ([a-z][a-z0-9_]*); anything else throws
// std::invalid_argument naming the value.
std::string point_cloud(std::string_view lidar);        // rt/zeus/lidar/<lidar>/points
std::string image_raw(std::string_view camera);         // rt/zeus/camera/<camera>/image_raw
std::string image_compressed(std::string_view camera);  // .../image_raw/compressed
std::string gnss_fix(std::string_view receiver);        // rt/zeus/gnss/<receiver>/fix
std::string gnss_velocity(std::string_view receiver);   // rt/zeus/gnss/<receiver>/velocity
std::string gnss_heading(std::string_view receiver);    // rt/zeus/gnss/<receiver>/heading
std::string imu(std::string_view imu);                  // rt/zeus/imu/<imu>/data

bool is_valid_device_name(std::string_view name);

}  // namespace zeus::interface::topics
