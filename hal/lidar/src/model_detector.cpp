#include "zeus/lidar/model_detector.hpp"

#include <cmath>
#include <cstdio>

namespace zeus::lidar {

std::optional<Model> ModelDetector::observe(const DataPacket& packet) {
  if (model_) return model_;
  for (const RawBlock& block : packet.blocks)
    if (block.flag == kLowerBlockFlag) return model_ = Model::kHdl64eS2;
  switch (static_cast<ProductId>(packet.factory_product)) {
    case ProductId::kVlp16:
    case ProductId::kPuckLite:
    case ProductId::kPuckHiRes:
      return model_ = Model::kVlp16;
    case ProductId::kVlp32c:
      return model_ = Model::kVlp32c;
    case ProductId::kHdl32e:
      break;
    default: {
      char text[96];
      std::snprintf(text, sizeof text, "unknown product id 0x%02X in factory byte 1205",
                    packet.factory_product);
      problem_ = text;
      return std::nullopt;
    }
  }
  const bool dual = packet.factory_return == static_cast<std::uint8_t>(ReturnMode::kDual);
  if (previous_0x21_us_) {
    std::int64_t delta_us = static_cast<std::int64_t>(packet.timestamp_us) -
                            static_cast<std::int64_t>(*previous_0x21_us_);
    if (delta_us < 0) delta_us += kMicrosecondsPerHour;
    const double blocks = dual ? 6.0 : 12.0;
    const double hdl32_us = blocks * timing(Model::kHdl32e).block_period_us;
    const double vlp16_us = blocks * timing(Model::kVlp16).block_period_us;
    if (std::fabs(static_cast<double>(delta_us) - hdl32_us) < 0.15 * hdl32_us)
      return model_ = Model::kHdl32e;
    if (std::fabs(static_cast<double>(delta_us) - vlp16_us) < 0.15 * vlp16_us)
      return model_ = Model::kVlp16;
    problem_ = "product id 0x21: packet spacing " + std::to_string(delta_us) +
               " us matches neither HDL-32E nor VLP-16 (packet lost?)";
  }
  previous_0x21_us_ = packet.timestamp_us;
  return std::nullopt;
}

}  // namespace zeus::lidar
