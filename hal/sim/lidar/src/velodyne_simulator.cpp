#include "zeus/sim_lidar/velodyne_simulator.hpp"

#include <cmath>

namespace zeus::sim_lidar {
namespace {

Point3 sub(const Point3& a, const Point3& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
Point3 add_scaled(const Point3& a, const Point3& d, double s) {
  return {a.x + d.x * s, a.y + d.y * s, a.z + d.z * s};
}
double norm(const Point3& a) {
  return std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
}

constexpr std::uint32_t kNotCached = 0xFFFFFFFFu;

}  // namespace

VelodyneSimulator::VelodyneSimulator(SimulatorConfig config)
    : config_(std::move(config)),
      geometry_(config_.model, config_.calibration,
                lidar::DecoderOptions{lidar::ReturnFilter::kAll, 0.4, 0.0,
                                      lidar::ReturnMode::kStrongest}) {
  const lidar::ModelTiming timing = lidar::timing(config_.model);
  const bool paired =
      lidar::is_hdl64(config_.model) || config_.return_mode == lidar::ReturnMode::kDual;
  packet_period_us_ = timing.block_period_us * (paired ? 6 : 12);
  cache_.assign(static_cast<std::size_t>(timing.lasers) * lidar::kAzimuthCount, kNotCached);
}

double VelodyneSimulator::packets_per_second() const {
  return 1e6 / packet_period_us_;
}

VelodyneSimulator::Encoded VelodyneSimulator::encode_return(int laser,
                                                            std::uint16_t azimuth) const {
  // The decoder's beam is piecewise linear in the raw distance: cast along its chord, then
  // along the local chord around the first hit, and read the raw distance off that.
  Encoded none{0, 0, {}};
  const lidar::Beam beam = geometry_.beam(laser, azimuth);
  double r = 10000.0;
  double half_span = 9000.0;
  std::optional<Hit> hit;
  Point3 origin{}, unit{};
  double counts_per_m = 0;
  for (int pass = 0; pass < 2; ++pass) {
    const double ra = std::max(r - half_span, 0.0), rb = r + half_span;
    const Point3 pa = beam.at(ra);
    const Point3 pb = beam.at(rb);
    const Point3 chord = sub(pb, pa);
    const double length = norm(chord);
    if (length <= 0) return none;
    unit = {chord.x / length, chord.y / length, chord.z / length};
    counts_per_m = (rb - ra) / length;
    origin = add_scaled(pa, unit, -ra / counts_per_m);  // where raw distance 0 would be
    hit = config_.scene.cast(origin, unit);
    if (!hit) return none;
    r = hit->distance_m * counts_per_m;
    half_span = 200.0;
  }
  const double raw = std::round(r);
  if (raw < 1.0 || raw > 65535.0) return none;
  const double range_m =
      raw * config_.calibration.distance_resolution_m +
      config_.calibration.lasers[static_cast<std::size_t>(laser)].dist_correction_m;
  if (range_m < 0.5 || range_m > lidar::timing(config_.model).max_range_m) return none;
  return {static_cast<std::uint16_t>(raw), hit->intensity,
          add_scaled(origin, unit, hit->distance_m)};
}

lidar::DataPacket VelodyneSimulator::packet_frame(std::int64_t utc_ns) const {
  const lidar::ModelTiming timing = lidar::timing(config_.model);
  const bool hdl64 = lidar::is_hdl64(config_.model);
  const bool dual = !hdl64 && config_.return_mode == lidar::ReturnMode::kDual;
  const int per_column = (hdl64 || dual) ? 2 : 1;
  lidar::DataPacket packet;
  packet.timestamp_us = static_cast<std::uint32_t>((utc_ns / 1000) % lidar::kMicrosecondsPerHour);
  if (hdl64) {
    // HDL-64E: rotating status bytes; send the UTC hour/minute/second ones.
    static constexpr char kTypes[] = {'H', 'M', 'S'};
    const std::int64_t seconds = utc_ns / 1'000'000'000;
    const int which = static_cast<int>((utc_ns / 1000 / 288) % 3);
    const int value = which == 0   ? static_cast<int>((seconds / 3600) % 24)
                      : which == 1 ? static_cast<int>((seconds / 60) % 60)
                                   : static_cast<int>(seconds % 60);
    packet.factory_return = static_cast<std::uint8_t>(kTypes[which]);
    packet.factory_product = static_cast<std::uint8_t>(value);
  } else {
    packet.factory_return = static_cast<std::uint8_t>(config_.return_mode);
    packet.factory_product = static_cast<std::uint8_t>(
        config_.model == lidar::Model::kVlp16    ? lidar::ProductId::kVlp16
        : config_.model == lidar::Model::kVlp32c ? lidar::ProductId::kVlp32c
                                                 : lidar::ProductId::kHdl32e);
  }
  const double deg_per_ns = config_.rpm / 60.0 * 360.0 * 1e-9;
  for (int column = 0; column < lidar::kBlocksPerPacket / per_column; ++column) {
    const double t_ns = static_cast<double>(utc_ns - config_.start_utc_ns) +
                        column * timing.block_period_us * 1000.0;
    double azimuth_deg = std::fmod(config_.start_azimuth_deg + deg_per_ns * t_ns, 360.0);
    if (azimuth_deg < 0) azimuth_deg += 360.0;
    const auto azimuth =
        static_cast<std::uint16_t>(std::lround(azimuth_deg * 100.0) % lidar::kAzimuthCount);
    for (int k = 0; k < per_column; ++k) {
      lidar::RawBlock& block = packet.blocks[column * per_column + k];
      block.azimuth = azimuth;
      block.flag = (hdl64 && k == 1) ? lidar::kLowerBlockFlag : lidar::kUpperBlockFlag;
    }
  }
  return packet;
}

void VelodyneSimulator::data_packet(std::int64_t utc_ns,
                                    std::span<std::uint8_t, lidar::kDataPacketBytes> out,
                                    std::vector<TruthReturn>* truth) {
  lidar::DataPacket packet = packet_frame(utc_ns);
  lidar::FiringAzimuths azimuths;
  geometry_.firing_azimuths(packet, azimuths);
  for (int b = 0; b < lidar::kBlocksPerPacket; ++b) {
    lidar::RawBlock& block = packet.blocks[b];
    for (int r = 0; r < lidar::kReturnsPerBlock; ++r) {
      const int laser = lidar::VelodyneDecoder::laser_of(block, r, config_.model);
      const std::uint16_t azimuth = azimuths[b][r];
      Encoded encoded{};
      std::uint32_t& cached =
          cache_[static_cast<std::size_t>(laser) * lidar::kAzimuthCount + azimuth];
      if (truth || cached == kNotCached) {
        encoded = encode_return(laser, azimuth);
        cached = encoded.raw_distance | (static_cast<std::uint32_t>(encoded.intensity) << 16);
      } else {
        encoded.raw_distance = static_cast<std::uint16_t>(cached & 0xFFFF);
        encoded.intensity = static_cast<std::uint8_t>(cached >> 16);
      }
      block.returns[r] = {encoded.raw_distance, encoded.intensity};
      if (truth && encoded.raw_distance != 0)
        truth->push_back({b, r, laser, azimuth, encoded.surface, encoded.raw_distance});
    }
  }
  lidar::encode_data_packet(packet, out);
}

void VelodyneSimulator::warm_up() {
  const int lasers = lidar::timing(config_.model).lasers;
  for (int laser = 0; laser < lasers; ++laser)
    for (int azimuth = 0; azimuth < lidar::kAzimuthCount; ++azimuth) {
      std::uint32_t& cached =
          cache_[static_cast<std::size_t>(laser) * lidar::kAzimuthCount + azimuth];
      if (cached != kNotCached) continue;
      const Encoded e = encode_return(laser, static_cast<std::uint16_t>(azimuth));
      cached = e.raw_distance | (static_cast<std::uint32_t>(e.intensity) << 16);
    }
}

void VelodyneSimulator::position_packet(
    std::int64_t utc_ns, double lat_deg, double lon_deg,
    std::span<std::uint8_t, lidar::kPositionPacketBytes> out) const {
  lidar::PositionPacket packet;
  packet.timestamp_us = static_cast<std::uint32_t>((utc_ns / 1000) % lidar::kMicrosecondsPerHour);
  packet.pps = lidar::PpsStatus::kLocked;
  // The $GPRMC names the last whole second, as a receiver's PPS-aligned sentence does.
  packet.nmea = lidar::format_rmc(utc_ns - utc_ns % 1'000'000'000, lat_deg, lon_deg, 0.0, 0.0);
  lidar::encode_position_packet(packet, out);
}

}  // namespace zeus::sim_lidar
