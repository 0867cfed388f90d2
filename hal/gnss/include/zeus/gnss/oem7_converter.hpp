// Turns decoded OEM7 logs into driver samples. Keeps the context a single log lacks: DOPs from
// PSRDOP2, INS sigmas from INSSTDEV (for INSPVA/INSPVAS), leap seconds from TIME.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>

#include "zeus/gnss/oem7.hpp"
#include "zeus/gnss/types.hpp"

namespace zeus::gnss {

struct Oem7ConverterOptions {
  double imu_rate_hz = 125.0;             // CORRIMUS sums increments at this rate (IMU-specific)
  double default_gps_minus_utc_s = 18.0;  // until a TIME log says otherwise
};

class Oem7Converter {
 public:
  using Sink = std::function<void(const GnssSample&)>;
  explicit Oem7Converter(Oem7ConverterOptions options = {}) : options_(options) {}

  void add(const oem7::Message& message, std::int64_t stamp_ns, const Sink& sink);

 private:
  std::int64_t utc_ns(const oem7::Header& h) const;
  Oem7ConverterOptions options_;
  std::optional<oem7::Psrdop2> dop_;
  std::optional<oem7::Insstdev> ins_sigma_;
  std::optional<double> gps_minus_utc_s_;
};

FixType fix_type_from_oem7(std::uint32_t pos_type);

}  // namespace zeus::gnss
