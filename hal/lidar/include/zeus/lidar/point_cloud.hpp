// One full revolution of a Velodyne, as the daemon streams it. The point layout matches the
// PointCloud2 fields velodyne_pointcloud users expect (x y z intensity ring time), so the DDS
// layer maps `points` with a single copy using the offsets below.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "zeus/lidar/model.hpp"

namespace zeus::lidar {

// Trivial on purpose (no member initialisers): decode buffers need no zero-fill. `LidarPoint{}`
// still zeroes every field.
struct LidarPoint {
  float x, y, z;             // metres; sensor frame: x forward (azimuth 0), y left, z up
  float intensity;           // calibrated reflectivity 0..255
  float time_s;              // firing time relative to PointCloud::stamp_ns
  std::uint16_t ring;        // 0 = lowest beam
  std::uint8_t return_type;  // ReturnType
  std::uint8_t laser_id;     // raw laser index in the packet (calibration order)
};
static_assert(sizeof(LidarPoint) == 24, "PointCloud2 point_step must stay 24");
static_assert(std::is_trivial_v<LidarPoint>);

struct PointField {
  const char* name;
  std::uint32_t offset;
  std::uint8_t datatype;  // sensor_msgs/PointField constant: 2 UINT8, 4 UINT16, 7 FLOAT32
  std::uint32_t count;
};
inline constexpr PointField kPointFields[] = {
    {"x", offsetof(LidarPoint, x), 7, 1},
    {"y", offsetof(LidarPoint, y), 7, 1},
    {"z", offsetof(LidarPoint, z), 7, 1},
    {"intensity", offsetof(LidarPoint, intensity), 7, 1},
    {"time", offsetof(LidarPoint, time_s), 7, 1},
    {"ring", offsetof(LidarPoint, ring), 4, 1},
    {"return_type", offsetof(LidarPoint, return_type), 2, 1},
    {"laser_id", offsetof(LidarPoint, laser_id), 2, 1},
};

// Where a cloud's absolute time comes from (best first).
enum class TimeSource : std::uint8_t {
  kGnssPps,  // sensor clock disciplined by PPS; hour from the $GPRMC: exact to the microsecond
  kGnss,     // sensor clock offset to a $GPRMC time without PPS: good to about a second
  kHost,     // sensor clock offset to the host's receive time (no GNSS)
};
const char* to_string(TimeSource source);

struct PointCloud {
  std::int64_t stamp_ns = 0;         // absolute UTC (ns since epoch) of the first firing
  std::int64_t receive_host_ns = 0;  // host receive time of the last packet (CLOCK_REALTIME)
  std::uint64_t sequence = 0;        // revolutions emitted by this scanner, from 0
  TimeSource time_source = TimeSource::kHost;
  Model model = Model::kVlp16;
  ReturnMode return_mode = ReturnMode::kStrongest;
  std::uint16_t rings = 0;
  std::uint32_t packets = 0;       // data packets that contributed
  std::uint32_t lost_packets = 0;  // inferred from azimuth gaps inside this revolution
  std::vector<LidarPoint> points;  // firing order
};

}  // namespace zeus::lidar
