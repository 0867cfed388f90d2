#include "zeus/lidar/time_join.hpp"

#include <cstdlib>

namespace zeus::lidar {

namespace {
constexpr std::int64_t kHourUs = kMicrosecondsPerHour;
constexpr std::int64_t kHourNs = kHourUs * 1000;
}  // namespace

const char* to_string(TimeSource source) {
  switch (source) {
    case TimeSource::kGnssPps:
      return "gnss+pps";
    case TimeSource::kGnss:
      return "gnss";
    case TimeSource::kHost:
      return "host";
  }
  return "?";
}

std::int64_t wrapped_delta_us(std::uint32_t a_us, std::uint32_t b_us) {
  std::int64_t delta = static_cast<std::int64_t>(a_us) - static_cast<std::int64_t>(b_us);
  delta %= kHourUs;
  if (delta >= kHourUs / 2) delta -= kHourUs;
  if (delta < -kHourUs / 2) delta += kHourUs;
  return delta;
}

void TimeJoiner::set_gnss_reference(std::uint32_t sensor_us, std::int64_t utc_ns, bool pps_locked) {
  const std::optional<std::uint32_t> previous_us = reference_us_;
  const std::int64_t previous_utc = reference_utc_ns_;
  reference_us_ = sensor_us;
  if (pps_locked) {
    // The hour containing utc_ns, moved by one if the sensor already wrapped (or not yet).
    std::int64_t hour_start_ns = utc_ns - (utc_ns % kHourNs);
    const std::int64_t utc_past_hour_us = (utc_ns % kHourNs) / 1000;
    const std::int64_t gap_us = static_cast<std::int64_t>(sensor_us) - utc_past_hour_us;
    if (gap_us > kHourUs / 2) hour_start_ns -= kHourNs;
    if (gap_us < -kHourUs / 2) hour_start_ns += kHourNs;
    reference_utc_ns_ = hour_start_ns + static_cast<std::int64_t>(sensor_us) * 1000;
    source_ = TimeSource::kGnssPps;
  } else {
    // Without PPS the $GPRMC names the second before the packet: keep a mapping that already
    // lands within that second (re-anchoring every packet would make time jump back and forth).
    if (source_ == TimeSource::kGnss && previous_us) {
      const std::int64_t predicted =
          previous_utc + wrapped_delta_us(sensor_us, *previous_us) * 1000;
      if (predicted >= utc_ns - 100'000'000 && predicted <= utc_ns + 1'100'000'000) {
        reference_us_ = previous_us;
        reference_utc_ns_ = previous_utc;
        return;
      }
    }
    reference_utc_ns_ = utc_ns;
    source_ = TimeSource::kGnss;
  }
}

bool TimeJoiner::on_position_packet(const PositionPacket& packet, std::string* error) {
  if (packet.nmea.empty()) {
    if (error) *error = "position packet carries no NMEA sentence";
    return false;
  }
  std::string why;
  const std::optional<RmcTime> rmc = parse_rmc_time(packet.nmea, &why);
  if (!rmc) {
    if (error) *error = "position packet NMEA: " + why;
    return false;
  }
  if (!rmc->valid) {
    if (error) *error = "position packet $GPRMC status is not 'A' (no fix)";
    return false;
  }
  set_gnss_reference(packet.timestamp_us, rmc->utc_ns, packet.pps == PpsStatus::kLocked);
  return true;
}

std::optional<std::int64_t> TimeJoiner::utc_of(std::uint32_t sensor_us) const {
  if (!reference_us_) return std::nullopt;
  return reference_utc_ns_ + wrapped_delta_us(sensor_us, *reference_us_) * 1000;
}

std::int64_t TimeJoiner::to_utc_ns(std::uint32_t sensor_us, std::int64_t host_utc_ns) {
  if (reference_us_) {
    const std::int64_t utc = reference_utc_ns_ + wrapped_delta_us(sensor_us, *reference_us_) * 1000;
    if (source_ != TimeSource::kHost || std::llabs(utc - host_utc_ns) < 500'000'000) {
      // Chain the reference so gaps longer than half an hour between calls cannot alias.
      reference_us_ = sensor_us;
      reference_utc_ns_ = utc;
      return utc;
    }
  }
  reference_us_ = sensor_us;
  reference_utc_ns_ = host_utc_ns;
  source_ = TimeSource::kHost;
  return host_utc_ns;
}

}  // namespace zeus::lidar
