#include "zeus/interface/topics.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace zeus::interface::topics {

bool is_valid_device_name(std::string_view name) {
  if (name.empty() || name.size() > 64 || !(name[0] >= 'a' && name[0] <= 'z')) return false;
  for (const char c : name) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  }
  return true;
}

namespace {
std::string device_topic(std::string_view kind, std::string_view device, std::string_view leaf) {
  if (!is_valid_device_name(device)) {
    throw std::invalid_argument(
        fmt::format("{} name '{}': expected [a-z][a-z0-9_]* (ROS name rules)", kind, device));
  }
  return fmt::format("rt/zeus/{}/{}/{}", kind, device, leaf);
}
}  // namespace

std::string point_cloud(std::string_view lidar) {
  return device_topic("lidar", lidar, "points");
}
std::string image_raw(std::string_view camera) {
  return device_topic("camera", camera, "image_raw");
}
std::string image_compressed(std::string_view camera) {
  return device_topic("camera", camera, "image_raw/compressed");
}
std::string gnss_fix(std::string_view receiver) {
  return device_topic("gnss", receiver, "fix");
}
std::string gnss_velocity(std::string_view receiver) {
  return device_topic("gnss", receiver, "velocity");
}
std::string gnss_heading(std::string_view receiver) {
  return device_topic("gnss", receiver, "heading");
}
std::string imu(std::string_view imu_name) {
  return device_topic("imu", imu_name, "data");
}

}  // namespace zeus::interface::topics
