// Velodyne db.xml (boost::serialization archive written by Velodyne's tools): centimetres and
// degrees, per-laser entries under DB/points_/item/px, intensity limits under
// DB/minIntensity_ and DB/maxIntensity_. Parsed with expat so errors carry line and column.
#include <expat.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <optional>

#include "zeus/lidar/calibration.hpp"

namespace zeus::lidar {
namespace {

struct XmlState {
  std::string source;
  XML_Parser parser = nullptr;
  std::vector<std::string> path;
  std::string text;
  std::string text_place;  // "file:line:col" of the element whose text we collect
  std::optional<double> dist_lsb_cm;
  std::vector<int> min_intensity, max_intensity;
  std::map<std::string, double> px;  // fields of the laser being read
  std::string px_place;
  std::vector<LaserCorrection> lasers;
  std::string error;  // first error; stops the parse
};

std::string place(XmlState& state) {
  return state.source + ':' + std::to_string(XML_GetCurrentLineNumber(state.parser)) + ':' +
         std::to_string(XML_GetCurrentColumnNumber(state.parser) + 1);
}

bool path_ends_with(const std::vector<std::string>& path, std::initializer_list<const char*> tail) {
  if (path.size() < tail.size()) return false;
  auto it = path.end() - static_cast<std::ptrdiff_t>(tail.size());
  for (const char* name : tail)
    if (*it++ != name) return false;
  return true;
}

void fail(XmlState& state, const std::string& message) {
  if (state.error.empty()) state.error = message;
  XML_StopParser(state.parser, XML_FALSE);
}

std::optional<double> number(XmlState& state, const std::string& field) {
  const char* begin = state.text.c_str();
  while (*begin == ' ' || *begin == '\n' || *begin == '\t' || *begin == '\r') ++begin;
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(begin, &end);
  while (end && (*end == ' ' || *end == '\n' || *end == '\t' || *end == '\r')) ++end;
  if (end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(value)) {
    fail(state, state.text_place + ": field '" + field + "' is not a number (" + state.text + ")");
    return std::nullopt;
  }
  return value;
}

void on_start(void* data, const XML_Char* name, const XML_Char**) {
  auto& state = *static_cast<XmlState*>(data);
  state.path.emplace_back(name);
  state.text.clear();
  state.text_place = place(state);
  if (state.path.back() == "px") {
    state.px.clear();
    state.px_place = state.text_place;
  }
}

void on_text(void* data, const XML_Char* text, int length) {
  auto& state = *static_cast<XmlState*>(data);
  state.text.append(text, static_cast<std::size_t>(length));
}

LaserCorrection laser_from_px(XmlState& state) {
  static const char* const kRequired[] = {"id_",
                                          "rotCorrection_",
                                          "vertCorrection_",
                                          "distCorrection_",
                                          "vertOffsetCorrection_",
                                          "horizOffsetCorrection_"};
  for (const char* field : kRequired)
    if (!state.px.count(field))
      fail(state, state.px_place + ": px is missing field '" + field + "'");
  LaserCorrection laser;
  if (!state.error.empty()) return laser;
  const double deg = M_PI / 180.0, cm = 0.01;
  auto get = [&](const char* key) { return state.px.count(key) ? state.px[key] : 0.0; };
  const double id = get("id_");
  if (!(id >= 0 && id <= 1e6) || id != std::floor(id)) {
    fail(state, state.px_place + ": field 'id_' is not a laser index (" + std::to_string(id) + ")");
    return laser;
  }
  laser.laser_id = static_cast<int>(id);
  laser.rot_correction_rad = get("rotCorrection_") * deg;
  laser.vert_correction_rad = get("vertCorrection_") * deg;
  laser.dist_correction_m = get("distCorrection_") * cm;
  laser.two_pt_correction_available =
      state.px.count("distCorrectionX_") && state.px.count("distCorrectionY_");
  laser.dist_correction_x_m = get("distCorrectionX_") * cm;
  laser.dist_correction_y_m = get("distCorrectionY_") * cm;
  laser.vert_offset_m = get("vertOffsetCorrection_") * cm;
  laser.horiz_offset_m = get("horizOffsetCorrection_") * cm;
  laser.focal_distance_m = get("focalDistance_") * cm;
  laser.focal_slope = get("focalSlope_");
  if (std::fabs(laser.vert_correction_rad) >= M_PI / 2)
    fail(state, state.px_place + ": field 'vertCorrection_' is not an elevation in degrees (" +
                    std::to_string(get("vertCorrection_")) + ")");
  return laser;
}

void on_end(void* data, const XML_Char*) {
  auto& state = *static_cast<XmlState*>(data);
  const std::vector<std::string>& path = state.path;
  const std::string& leaf = path.back();
  if (path_ends_with(path, {"DB", "distLSB_"})) {
    state.dist_lsb_cm = number(state, "distLSB_");
  } else if (path_ends_with(path, {"minIntensity_", "item"}) ||
             path_ends_with(path, {"maxIntensity_", "item"})) {
    const bool is_min = path[path.size() - 2] == "minIntensity_";
    if (const auto value = number(state, path[path.size() - 2])) {
      // fail() only records the error (expat stops later): never convert the bad value.
      if (*value < 0 || *value > 255 || *value != std::floor(*value))
        fail(state, state.text_place + ": field '" + path[path.size() - 2] + "' outside 0..255 (" +
                        state.text + ")");
      else
        (is_min ? state.min_intensity : state.max_intensity).push_back(static_cast<int>(*value));
    }
  } else if (path.size() >= 2 && path[path.size() - 2] == "px") {
    if (const auto value = number(state, leaf)) state.px[leaf] = *value;
  } else if (leaf == "px") {
    state.lasers.push_back(laser_from_px(state));
  }
  state.path.pop_back();
  state.text.clear();
}

}  // namespace

Calibration parse_calibration_db_xml(std::string_view text, std::string_view source_name) {
  XmlState state;
  state.source = std::string(source_name);
  std::unique_ptr<XML_ParserStruct, decltype(&XML_ParserFree)> parser(XML_ParserCreate(nullptr),
                                                                      &XML_ParserFree);
  if (!parser) throw CalibrationError(state.source + ": cannot create XML parser");
  state.parser = parser.get();
  XML_SetUserData(parser.get(), &state);
  XML_SetElementHandler(parser.get(), on_start, on_end);
  XML_SetCharacterDataHandler(parser.get(), on_text);
  if (text.size() > (1u << 30)) throw CalibrationError(state.source + ": file too large");
  const XML_Status status =
      XML_Parse(parser.get(), text.data(), static_cast<int>(text.size()), XML_TRUE);
  if (!state.error.empty()) throw CalibrationError(state.error);
  if (status != XML_STATUS_OK)
    throw CalibrationError(place(state) + ": " + XML_ErrorString(XML_GetErrorCode(parser.get())));
  if (state.lasers.empty())
    throw CalibrationError(state.source + ": no DB/points_/item/px entries");
  Calibration calibration;
  calibration.source = state.source;
  if (state.dist_lsb_cm) {
    if (*state.dist_lsb_cm <= 0 || *state.dist_lsb_cm > 10)
      throw CalibrationError(state.source + ": field 'distLSB_' out of (0, 10] cm (" +
                             std::to_string(*state.dist_lsb_cm) + ")");
    calibration.distance_resolution_m = *state.dist_lsb_cm * 0.01;
  }
  calibration.lasers.resize(state.lasers.size());
  std::vector<bool> seen(state.lasers.size(), false);
  for (std::size_t index = 0; index < state.lasers.size(); ++index) {
    LaserCorrection laser = state.lasers[index];
    if (laser.laser_id < 0 || laser.laser_id >= static_cast<int>(state.lasers.size()) ||
        seen[laser.laser_id])
      throw CalibrationError(state.source + ": px #" + std::to_string(index) +
                             ": field 'id_' duplicate or out of range (" +
                             std::to_string(laser.laser_id) + ")");
    seen[laser.laser_id] = true;
    if (laser.laser_id < static_cast<int>(state.min_intensity.size()))
      laser.min_intensity = state.min_intensity[laser.laser_id];
    if (laser.laser_id < static_cast<int>(state.max_intensity.size()))
      laser.max_intensity = state.max_intensity[laser.laser_id];
    if (laser.min_intensity > laser.max_intensity) laser.max_intensity = 255;
    calibration.lasers[laser.laser_id] = laser;
  }
  return calibration;
}

}  // namespace zeus::lidar
