#include "zeus/lidar/model.hpp"

#include <algorithm>
#include <cctype>
#include <string>

namespace zeus::lidar {

ModelTiming timing(Model model) {
  switch (model) {
    // VLP-16 manual: 2.304 us between lasers, 55.296 us per sequence, two per block.
    case Model::kVlp16:
      return {16, 2, 110.592, 2.304, 1, 754.0, 100.0};
    // VLP-32C: lasers fire in pairs every 2.304 us; 55.296 us per block.
    case Model::kVlp32c:
      return {32, 1, 55.296, 2.304, 2, 1507.0, 200.0};
    // HDL-32E: 1.152 us between lasers, 46.08 us per block.
    case Model::kHdl32e:
      return {32, 1, 46.08, 1.152, 1, 1808.0, 100.0};
    // HDL-64E: upper and lower blocks of one column fire together; six columns per packet
    // at 3472 packets/s gives 48 us per column (lasers of a column share its time).
    case Model::kHdl64eS2:
    case Model::kHdl64eS3:
      return {64, 1, 1e6 / (3472.0 * 6.0), 0.0, 32, 3472.0, 120.0};
  }
  return {0, 1, 0.0, 0.0, 1, 0.0, 0.0};
}

std::string_view to_string(Model model) {
  switch (model) {
    case Model::kVlp16:
      return "VLP-16";
    case Model::kVlp32c:
      return "VLP-32C";
    case Model::kHdl32e:
      return "HDL-32E";
    case Model::kHdl64eS2:
      return "HDL-64E S2";
    case Model::kHdl64eS3:
      return "HDL-64E S3";
  }
  return "?";
}

std::string_view to_string(ReturnMode mode) {
  switch (mode) {
    case ReturnMode::kStrongest:
      return "strongest";
    case ReturnMode::kLast:
      return "last";
    case ReturnMode::kDual:
      return "dual";
  }
  return "?";
}

namespace {
std::string normalized(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (c == '-' || c == '_' || c == ' ') continue;
    out.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  }
  return out;
}
}  // namespace

std::optional<Model> parse_model(std::string_view text) {
  const std::string name = normalized(text);
  if (name == "vlp16" || name == "puck") return Model::kVlp16;
  if (name == "vlp32c" || name == "ultrapuck") return Model::kVlp32c;
  if (name == "hdl32e" || name == "hdl32") return Model::kHdl32e;
  if (name == "hdl64es2" || name == "hdl64es2.1" || name == "hdl64e" || name == "hdl64")
    return Model::kHdl64eS2;
  if (name == "hdl64es3") return Model::kHdl64eS3;
  return std::nullopt;
}

std::optional<ReturnFilter> parse_return_filter(std::string_view text) {
  const std::string name = normalized(text);
  if (name == "all" || name == "dual") return ReturnFilter::kAll;
  if (name == "strongest") return ReturnFilter::kStrongest;
  if (name == "last") return ReturnFilter::kLast;
  return std::nullopt;
}

}  // namespace zeus::lidar
