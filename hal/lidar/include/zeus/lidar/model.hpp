// Velodyne sensor models, return modes and the firing timing each model's packets follow.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace zeus::lidar {

enum class Model : std::uint8_t { kVlp16, kVlp32c, kHdl32e, kHdl64eS2, kHdl64eS3 };

// Factory byte 1204 of a data packet (HDL-64E packets carry status bytes there instead).
enum class ReturnMode : std::uint8_t { kStrongest = 0x37, kLast = 0x38, kDual = 0x39 };

// Which return a point came from (dual mode emits both).
enum class ReturnType : std::uint8_t { kStrongest = 0, kLast = 1 };

// Which returns a decoder keeps when the sensor sends both.
enum class ReturnFilter : std::uint8_t { kAll, kStrongest, kLast };

struct ModelTiming {
  int lasers;                   // lasers in the sensor
  int sequences_per_block;      // VLP-16 packs two 16-laser firing sequences per block
  double block_period_us;       // time between consecutive blocks' first firings
  double laser_period_us;       // time between lasers of one sequence (0 = simultaneous)
  int lasers_per_firing_group;  // lasers that fire together (VLP-32C fires pairs)
  double packets_per_second;    // nominal single-return rate
  double max_range_m;
};

ModelTiming timing(Model model);
std::string_view to_string(Model model);
std::string_view to_string(ReturnMode mode);
// "vlp16", "VLP-16", "hdl64e_s2", ... (case and '-'/'_' insensitive); nullopt if unknown.
std::optional<Model> parse_model(std::string_view text);
std::optional<ReturnFilter> parse_return_filter(std::string_view text);

constexpr bool is_hdl64(Model model) {
  return model == Model::kHdl64eS2 || model == Model::kHdl64eS3;
}

}  // namespace zeus::lidar
