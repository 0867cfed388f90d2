// A simulated Velodyne: packets a real sensor of the given model and calibration would send
// while spinning in a Scene. Uses the driver's own encoder (packet.hpp) and inverts the
// driver's decoder geometry (VelodyneDecoder::point_at), so decode(simulate(scene)) returns the
// scene's surface points to within the 2 mm range quantisation.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "zeus/lidar/decoder.hpp"
#include "zeus/lidar/packet.hpp"
#include "zeus/sim_lidar/scene.hpp"

namespace zeus::sim_lidar {

struct SimulatorConfig {
  lidar::Model model = lidar::Model::kVlp16;
  lidar::Calibration calibration;
  double rpm = 600.0;
  lidar::ReturnMode return_mode = lidar::ReturnMode::kStrongest;
  double start_azimuth_deg = 0.0;  // azimuth at start_utc_ns
  std::int64_t start_utc_ns = 0;
  Scene scene = Scene::default_scene();
};

// Ground truth of one return the simulator encoded.
struct TruthReturn {
  int block = 0;
  int return_index = 0;
  int laser = 0;
  std::uint16_t azimuth = 0;
  Point3 surface;  // where the beam met the scene
  std::uint16_t raw_distance = 0;
};

class VelodyneSimulator {
 public:
  explicit VelodyneSimulator(SimulatorConfig config);

  double packets_per_second() const;
  // The data packet whose first firing is at `utc_ns`. Records each encoded return when
  // `truth` is given (slow path, no cache).
  void data_packet(std::int64_t utc_ns, std::span<std::uint8_t, lidar::kDataPacketBytes> out,
                   std::vector<TruthReturn>* truth = nullptr);
  // The data packet at `utc_ns` without returns: timestamp, factory bytes, block flags and
  // azimuths as the spinning sensor fills them (other renderers fill the returns).
  lidar::DataPacket packet_frame(std::int64_t utc_ns) const;
  // Position packet at `utc_ns`: timestamp, PPS locked, a $GPRMC at the given place.
  void position_packet(std::int64_t utc_ns, double lat_deg, double lon_deg,
                       std::span<std::uint8_t, lidar::kPositionPacketBytes> out) const;
  // Ray casts every (laser, azimuth) into the cache so sending never falls behind real time.
  void warm_up();
  // The spin passes start_azimuth_deg at `start_utc_ns` (the cache stays valid).
  void restart(std::int64_t start_utc_ns) { config_.start_utc_ns = start_utc_ns; }
  const lidar::VelodyneDecoder& geometry() const { return geometry_; }

 private:
  struct Encoded {
    std::uint16_t raw_distance;
    std::uint8_t intensity;
    Point3 surface;
  };
  Encoded encode_return(int laser, std::uint16_t azimuth) const;

  SimulatorConfig config_;
  lidar::VelodyneDecoder geometry_;
  double packet_period_us_;
  // Scene is static: cache each (laser, azimuth) return, packed as distance | intensity << 16.
  std::vector<std::uint32_t> cache_;
};

}  // namespace zeus::sim_lidar
