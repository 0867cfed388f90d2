// libFuzzer target: arbitrary bytes through everything that parses Velodyne input. The input
// is a stream of [port u8][length u16 LE][payload] records fed to scanners (model detected,
// and HDL-64E configured), plus the raw input to each packet decoder and the RMC parser.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "zeus/lidar/packet.hpp"
#include "zeus/lidar/scanner.hpp"

namespace {

zeus::lidar::Calibration hdl64_calibration() {
  zeus::lidar::Calibration c;
  for (int id = 0; id < 64; ++id) {
    zeus::lidar::LaserCorrection l;
    l.laser_id = id;
    l.vert_correction_rad = (-24.0 + id * 0.4) * 0.0174533;
    l.rot_correction_rad = (id % 7 - 3) * 0.02;
    l.dist_correction_m = 1.4;
    l.two_pt_correction_available = true;
    l.dist_correction_x_m = 1.45;
    l.dist_correction_y_m = 1.38;
    l.vert_offset_m = 0.2;
    l.horiz_offset_m = id % 2 ? -0.026 : 0.026;
    l.focal_distance_m = 12;
    l.focal_slope = 1.3;
    c.lasers.push_back(l);
  }
  return c;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace zeus::lidar;
  const std::span<const std::uint8_t> input(data, size);
  DataPacket packet;
  (void)decode_data_packet(input, packet);
  PositionPacket position;
  (void)decode_position_packet(input, position);
  (void)parse_rmc_time(std::string_view(reinterpret_cast<const char*>(data), size));

  std::size_t points = 0;
  LidarScanner detected(ScannerConfig{}, [&](PointCloud&& c) { points += c.points.size(); });
  ScannerConfig hdl64;
  hdl64.model = Model::kHdl64eS2;
  hdl64.calibration = hdl64_calibration();
  hdl64.cut_azimuth_deg = 90;
  LidarScanner configured(hdl64, [&](PointCloud&& c) { points += c.points.size(); });
  std::size_t at = 0;
  std::int64_t t = 1'797'156'000'000'000'000;
  while (at + 3 <= size) {
    const std::uint8_t port = data[at];
    const std::size_t length =
        std::min<std::size_t>(data[at + 1] | (data[at + 2] << 8), size - at - 3);
    const std::span<const std::uint8_t> payload(data + at + 3, length);
    at += 3 + length;
    t += 288'000;
    for (LidarScanner* scanner : {&detected, &configured}) {
      if (port & 1) {
        scanner->on_position_packet(payload, t);
      } else {
        scanner->on_data_packet(payload, t);
      }
    }
  }
  detected.flush();
  configured.flush();
  return points == static_cast<std::size_t>(-1);  // keep `points` observable
}
