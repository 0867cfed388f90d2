#include "zeus/lidar/scanner.hpp"

#include <cmath>
#include <cstdio>

namespace zeus::lidar {
namespace {

int forward_cdeg(int from, int to) {
  int delta = (to - from) % kAzimuthCount;
  if (delta < 0) delta += kAzimuthCount;
  return delta;
}

// True if rotating forward from `from` to `to` passes `cut` (reaching it counts).
bool crosses(int from, int to, int cut) {
  if (from < 0) return false;
  const int step = forward_cdeg(from, to);
  const int to_cut = forward_cdeg(from, cut);
  return step > 0 && step < kAzimuthCount / 2 && to_cut > 0 && to_cut <= step;
}

// What a data packet's factory byte says the sensor is, for messages: "factory byte 1205 =
// 0x22 (VLP-16)"; HDL-64E packets carry lower-block flags instead.
std::string packet_identity(const DataPacket& packet) {
  for (const RawBlock& block : packet.blocks)
    if (block.flag == kLowerBlockFlag) return "lower-block flags (HDL-64E)";
  char text[64];
  const char* model = "unknown";
  switch (static_cast<ProductId>(packet.factory_product)) {
    case ProductId::kHdl32e:
      model = "HDL-32E or early VLP-16";
      break;
    case ProductId::kVlp16:
    case ProductId::kPuckLite:
    case ProductId::kPuckHiRes:
      model = "VLP-16";
      break;
    case ProductId::kVlp32c:
      model = "VLP-32C";
      break;
  }
  std::snprintf(text, sizeof text, "factory byte 1205 = 0x%02X (%s)", packet.factory_product,
                model);
  return text;
}

// The model a packet's product id names for sure (0x21 is an HDL-32E or an old VLP-16).
std::optional<Model> product_model(const DataPacket& packet) {
  switch (static_cast<ProductId>(packet.factory_product)) {
    case ProductId::kVlp16:
    case ProductId::kPuckLite:
    case ProductId::kPuckHiRes:
      return Model::kVlp16;
    case ProductId::kVlp32c:
      return Model::kVlp32c;
    default:
      return std::nullopt;
  }
}

}  // namespace

LidarScanner::LidarScanner(ScannerConfig config, CloudCallback on_cloud)
    : config_(std::move(config)), on_cloud_(std::move(on_cloud)) {
  double cut = std::fmod(config_.cut_azimuth_deg, 360.0);
  if (cut < 0) cut += 360.0;
  cut_azimuth_ = static_cast<std::uint16_t>(std::lround(cut * 100.0) % kAzimuthCount);
  if (config_.model) {
    Calibration calibration =
        config_.calibration ? *config_.calibration : builtin_calibration(*config_.model);
    decoder_ =
        std::make_unique<VelodyneDecoder>(*config_.model, std::move(calibration), config_.decoder);
  }
}

std::optional<Model> LidarScanner::model() const {
  if (decoder_) return decoder_->model();
  return std::nullopt;
}

void LidarScanner::reject(std::string reason) {
  ++stats_.rejected;
  stats_.last_error = std::move(reason);
}

bool LidarScanner::ensure_decoder(const DataPacket& packet) {
  if (decoder_) {
    // A configured HDL-64E must see lower blocks and the others none: catches a wrong model.
    const bool has_lower = packet.blocks[1].flag == kLowerBlockFlag;
    const std::optional<Model> named = has_lower ? std::nullopt : product_model(packet);
    if (has_lower != is_hdl64(decoder_->model()) || (named && *named != decoder_->model())) {
      reject("packet's " + packet_identity(packet) + " does not match the configured " +
             std::string(to_string(decoder_->model())));
      return false;
    }
    return true;
  }
  const std::optional<Model> model = detector_.observe(packet);
  if (!model) {
    if (!detector_.problem().empty()) reject(detector_.problem());
    return false;
  }
  try {
    Calibration calibration =
        config_.calibration ? *config_.calibration : builtin_calibration(*model);
    decoder_ = std::make_unique<VelodyneDecoder>(*model, std::move(calibration), config_.decoder);
  } catch (const CalibrationError& e) {
    // The calibration is refused against what the packets say the sensor is.
    reject("packets say " + std::string(to_string(*model)) + " (" + packet_identity(packet) +
           "): " + e.what());
    detector_ = ModelDetector{};
    return false;
  }
  return true;
}

void LidarScanner::start_cloud(std::uint32_t packet_us, float column_offset_us) {
  cloud_.points.clear();
  cloud_.points.reserve(reserve_points_);
  cloud_start_us_ = packet_us;
  cloud_start_offset_us_ = column_offset_us;
  cloud_.packets = 0;
  cloud_.lost_packets = 0;
  cloud_open_ = true;
}

void LidarScanner::emit() {
  if (cloud_open_ && (cut_seen_ || config_.emit_first_partial) && !cloud_.points.empty()) {
    cloud_.sequence = stats_.clouds++;
    cloud_.model = decoder_->model();
    cloud_.rings = decoder_->rings();
    cloud_.time_source = time_.source();
    cloud_.stamp_ns = time_.utc_of(cloud_start_us_).value_or(last_receive_ns_) +
                      static_cast<std::int64_t>(cloud_start_offset_us_ * 1000.0f);
    cloud_.receive_host_ns = last_receive_ns_;
    stats_.points += cloud_.points.size();
    reserve_points_ = std::max(reserve_points_, cloud_.points.size() + cloud_.points.size() / 8);
    PointCloud out = std::move(cloud_);
    cloud_ = PointCloud{};
    if (on_cloud_) on_cloud_(std::move(out));
  }
  cloud_.points.clear();
  cloud_open_ = false;
}

void LidarScanner::on_data_packet(std::span<const std::uint8_t> bytes,
                                  std::int64_t receive_utc_ns) {
  if (const auto error = decode_data_packet(bytes, packet_)) {
    reject("data packet: " + error->describe());
    return;
  }
  if (!decoder_) {
    const bool known = ensure_decoder(packet_);
    if (!known) {
      if (detector_.problem().empty()) undetected_.emplace(packet_, receive_utc_ns);
      return;
    }
    if (undetected_) {
      const DataPacket current = packet_;
      packet_ = undetected_->first;
      process(undetected_->second);
      undetected_.reset();
      packet_ = current;
    }
  } else if (!ensure_decoder(packet_)) {
    return;
  }
  process(receive_utc_ns);
}

void LidarScanner::process(std::int64_t receive_utc_ns) {
  ++stats_.data_packets;
  last_receive_ns_ = receive_utc_ns;
  cloud_.return_mode = decoder_->return_mode(packet_);
  time_.to_utc_ns(packet_.timestamp_us, receive_utc_ns);  // anchors the host fallback
  const std::uint32_t packet_us = packet_.timestamp_us;
  const auto since_cloud_start_s = [&] {
    return static_cast<float>(wrapped_delta_us(packet_us, cloud_start_us_)) * 1e-6f -
           cloud_start_offset_us_ * 1e-6f;
  };

  VelodyneDecoder::Columns cols;
  const int n = decoder_->columns(packet_, cols);

  // Loss: the gap from the previous packet against this packet's own azimuth rate.
  int lost_here = 0;
  if (last_packet_azimuth_ >= 0 && n > 1) {
    const int span = forward_cdeg(cols[0].azimuth, cols[n - 1].azimuth);
    const double per_packet = static_cast<double>(span) * n / (n - 1);
    const int gap = forward_cdeg(last_packet_azimuth_, cols[0].azimuth);
    if (per_packet > 0 && gap < kAzimuthCount / 2 && gap > 1.5 * per_packet)
      lost_here = static_cast<int>(std::lround(gap / per_packet)) - 1;
  }
  if (lost_here > 0) {
    stats_.lost_packets += static_cast<std::uint64_t>(lost_here);
    if (cloud_open_) cloud_.lost_packets += static_cast<std::uint32_t>(lost_here);
  }
  last_packet_azimuth_ = cols[0].azimuth;

  // The very first firing may sit right on the cut: then this revolution is whole.
  if (last_azimuth_ < 0 && forward_cdeg(cut_azimuth_, cols[0].azimuth) <= cols[0].azimuth_step)
    cut_seen_ = true;
  int first = 0;
  for (int i = 0; i < n; ++i) {
    if (crosses(last_azimuth_, cols[i].azimuth, cut_azimuth_)) {
      if (cloud_open_ && i > first) {
        decoder_->decode_columns(packet_, cols, first, i, since_cloud_start_s(), cloud_.points);
        ++cloud_.packets;
      }
      emit();
      cut_seen_ = true;
      first = i;
      // The new revolution starts at this column's firing; its points keep the packet base.
      start_cloud(packet_us, cols[i].offset_us);
    }
    last_azimuth_ = cols[i].azimuth;
  }
  if (!cloud_open_) start_cloud(packet_us, cols[0].offset_us);
  decoder_->decode_columns(packet_, cols, first, n, since_cloud_start_s(), cloud_.points);
  ++cloud_.packets;
}

void LidarScanner::on_position_packet(std::span<const std::uint8_t> bytes, std::int64_t) {
  PositionPacket packet;
  if (const auto error = decode_position_packet(bytes, packet)) {
    reject("position packet: " + error->describe());
    return;
  }
  ++stats_.position_packets;
  std::string why;
  // A position packet without a usable $GPRMC is normal (no GNSS wired): not an error.
  time_.on_position_packet(packet, &why);
}

void LidarScanner::flush() {
  if (decoder_) emit();
}

}  // namespace zeus::lidar
