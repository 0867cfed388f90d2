// The pure heart of the LIDAR driver: raw UDP payloads in, full revolutions out. Detects the
// model, decodes through the calibration, cuts revolutions at a configured azimuth, joins
// sensor time with GNSS time, rejects and counts malformed packets and infers lost ones from
// azimuth gaps. No sockets, threads or clocks: receive times are passed in.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "zeus/lidar/calibration.hpp"
#include "zeus/lidar/decoder.hpp"
#include "zeus/lidar/model_detector.hpp"
#include "zeus/lidar/point_cloud.hpp"
#include "zeus/lidar/time_join.hpp"

namespace zeus::lidar {

struct ScannerConfig {
  std::optional<Model> model;              // nullopt = detect from the packets
  std::optional<Calibration> calibration;  // nullopt = builtin (VLP-16, HDL-32E only)
  double cut_azimuth_deg = 0.0;            // revolutions start at this firing azimuth
  DecoderOptions decoder;
  bool emit_first_partial = false;  // also emit the part revolution before the first cut
};

struct ScannerStats {
  std::uint64_t data_packets = 0;      // accepted
  std::uint64_t position_packets = 0;  // accepted
  std::uint64_t rejected = 0;          // malformed, short, wrong model: never decoded
  std::uint64_t lost_packets = 0;      // inferred from azimuth gaps
  std::uint64_t clouds = 0;
  std::uint64_t points = 0;
  std::string last_error;  // newest rejection reason
};

class LidarScanner {
 public:
  using CloudCallback = std::function<void(PointCloud&&)>;
  // Throws CalibrationError if the configured model and calibration do not fit.
  LidarScanner(ScannerConfig config, CloudCallback on_cloud);

  // `receive_utc_ns`: host receive time (CLOCK_REALTIME), used when no GNSS time is known.
  void on_data_packet(std::span<const std::uint8_t> bytes, std::int64_t receive_utc_ns);
  void on_position_packet(std::span<const std::uint8_t> bytes, std::int64_t receive_utc_ns);
  // Emits the revolution in progress (end of a replay).
  void flush();

  const ScannerStats& stats() const { return stats_; }
  std::optional<Model> model() const;
  TimeSource time_source() const { return time_.source(); }

 private:
  void reject(std::string reason);
  void process(std::int64_t receive_utc_ns);
  bool ensure_decoder(const DataPacket& packet);
  void start_cloud(std::uint32_t packet_us, float column_offset_us);
  void emit();

  ScannerConfig config_;
  CloudCallback on_cloud_;
  ModelDetector detector_;
  std::unique_ptr<VelodyneDecoder> decoder_;
  TimeJoiner time_;
  ScannerStats stats_;
  DataPacket packet_;  // scratch, reused
  // A packet that arrived while the model was still being detected, decoded once it is known.
  std::optional<std::pair<DataPacket, std::int64_t>> undetected_;
  PointCloud cloud_;
  bool cloud_open_ = false;  // cloud_ has a start time
  bool cut_seen_ = false;    // a cut has been crossed: cloud_ is a whole revolution
  int last_azimuth_ = -1;    // of the previous firing column
  int last_packet_azimuth_ = -1;
  std::uint16_t cut_azimuth_ = 0;
  std::int64_t last_receive_ns_ = 0;
  // Sensor time of the open cloud's first firing: point times are sensor-clock deltas from it,
  // so a GNSS reference arriving mid-revolution cannot tear the revolution apart.
  std::uint32_t cloud_start_us_ = 0;  // timestamp of the packet it started in
  float cloud_start_offset_us_ = 0;   // its first column's firing offset in that packet
  std::size_t reserve_points_ = 0;
};

}  // namespace zeus::lidar
