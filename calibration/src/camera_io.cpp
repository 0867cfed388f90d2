#include "zeus/calibration/camera_io.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <fstream>
#include <opencv2/core/persistence.hpp>
#include <sstream>

#include "yaml_lists.hpp"
#include "zeus/calibration/error.hpp"

namespace zeus::calibration {
namespace {

std::string numbers(const std::vector<double>& values) {
  std::string out;
  for (std::size_t i = 0; i < values.size(); ++i) {
    out += fmt::format("{}{:.10g}", i ? ", " : "", values[i]);
  }
  return out;
}

std::vector<double> k_row_major(const CameraModel& c) {
  return {c.fx, c.skew, c.cx, 0, c.fy, c.cy, 0, 0, 1};
}

void set_k(CameraModel& c, const std::vector<double>& k, hal::YamlMap& map, std::string_view key) {
  if (k[3] != 0 || k[6] != 0 || k[7] != 0 || k[8] != 1) {
    map.fail(key, "not a camera matrix (expected 0 0 1 in the last row)");
  }
  c.fx = k[0];
  c.skew = k[1];
  c.cx = k[2];
  c.fy = k[4];
  c.cy = k[5];
}

// plumb_bob files often carry 4 coefficients (k3 = 0) and rational ones sometimes 5.
void set_distortion(CameraModel& c, std::vector<double> d, hal::YamlMap& map,
                    std::string_view key) {
  const std::size_t need = coefficient_count(c.model);
  if (c.model == DistortionModel::plumb_bob && d.size() == 4) d.push_back(0.0);
  if (d.size() != need) {
    map.fail(key,
             fmt::format("{} needs {} coefficients, found {}", to_string(c.model), need, d.size()));
  }
  c.distortion = std::move(d);
}

DistortionModel distortion_model(hal::YamlMap& map, std::string_view key) {
  map.require(key);
  std::string name;
  map.text(key, name);
  try {
    return parse_distortion_model(name);
  } catch (const InputError& e) {
    map.fail(key, e.what());
  }
}

// A `{rows, cols, data}` matrix; rows or cols <= 0 take any count.
std::vector<double> matrix_data(hal::YamlMap& parent, std::string_view key, int rows, int cols) {
  parent.require(key);
  auto m = *parent.map(key);
  int r = 0, c = 0;
  m.require("rows");
  m.require("cols");
  m.integer("rows", r, 1, 64);
  m.integer("cols", c, 1, 64);
  if ((rows > 0 && r != rows) || (cols > 0 && c != cols)) {
    parent.fail(key, fmt::format("expected {}x{}, found {}x{}", rows, cols, r, c));
  }
  auto data = yaml_required_numbers(m, "data", static_cast<std::size_t>(r * c));
  m.finish();
  return data;
}

CameraModel parse_ros(hal::YamlMap& doc) {
  CameraModel c;
  doc.require("image_width");
  doc.require("image_height");
  doc.integer("image_width", c.width, 1, 100000);
  doc.integer("image_height", c.height, 1, 100000);
  doc.text("camera_name", c.name);
  c.model = distortion_model(doc, "distortion_model");
  set_k(c, matrix_data(doc, "camera_matrix", 3, 3), doc, "camera_matrix");
  set_distortion(c, matrix_data(doc, "distortion_coefficients", 1, 0), doc,
                 "distortion_coefficients");
  if (doc.has("rectification_matrix")) matrix_data(doc, "rectification_matrix", 3, 3);
  if (doc.has("projection_matrix")) matrix_data(doc, "projection_matrix", 3, 4);
  doc.finish();
  return c;
}

CameraModel parse_camera_info(hal::YamlMap& doc) {
  CameraModel c;
  doc.require("width");
  doc.require("height");
  doc.integer("width", c.width, 1, 100000);
  doc.integer("height", c.height, 1, 100000);
  c.model = distortion_model(doc, "distortion_model");
  set_k(c, yaml_required_numbers(doc, "K", 9), doc, "K");
  set_distortion(c, yaml_required_numbers(doc, "D"), doc, "D");
  // The rest of a CameraInfo message says nothing about the intrinsics.
  for (const char* other : {"header", "R", "P", "binning_x", "binning_y", "roi"}) {
    doc.child(other);
  }
  doc.finish();
  return c;
}

// A camchain holds any number of cameras (cam0, cam1, ...): the one asked for, or the only one.
CameraModel parse_kalibr(hal::YamlMap& doc, const std::string& entry) {
  const YAML::Node& root = doc.node();
  std::string name = entry;
  if (name.empty()) {
    if (root.size() != 1) {
      doc.fail("", fmt::format("{} cameras in the camchain; name the one to use", root.size()));
    }
    name = root.begin()->first.as<std::string>();
  } else if (!doc.has(name)) {
    doc.fail(name, "no such camera in the camchain");
  }
  auto cam = *doc.map(name);
  std::string projection;
  cam.require("camera_model");
  cam.text("camera_model", projection, {"pinhole"});
  CameraModel c;
  c.name = name;
  const auto in = yaml_required_numbers(cam, "intrinsics", 4);
  c.fx = in[0];
  c.fy = in[1];
  c.cx = in[2];
  c.cy = in[3];
  const auto res = yaml_required_numbers(cam, "resolution", 2);
  c.width = static_cast<int>(res[0]);
  c.height = static_cast<int>(res[1]);
  std::string model;
  cam.require("distortion_model");
  cam.text("distortion_model", model, {"radtan", "equidistant"});
  c.model = model == "radtan" ? DistortionModel::plumb_bob : DistortionModel::equidistant;
  set_distortion(c, yaml_required_numbers(cam, "distortion_coeffs", 4), cam, "distortion_coeffs");
  // A camchain entry's extrinsics and topic say nothing about the intrinsics.
  for (const char* other :
       {"rostopic", "T_cam_imu", "T_cn_cnm1", "cam_overlaps", "timeshift_cam_imu"}) {
    cam.child(other);
  }
  cam.finish();
  return c;
}

CameraModel parse_opencv(const std::string& text, const std::string& src) {
  cv::FileStorage fs;
  try {
    fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  } catch (const cv::Exception& e) {
    throw InputError(fmt::format("{}: not an OpenCV FileStorage file: {}", src, e.msg));
  }
  const cv::FileNode root = fs.root();
  static const char* known[] = {"image_width",
                                "image_height",
                                "camera_name",
                                "camera_matrix",
                                "distortion_coefficients",
                                "distortion_model",
                                "avg_reprojection_error"};
  for (const auto& key : root.keys()) {
    if (std::find(std::begin(known), std::end(known), key) == std::end(known)) {
      throw InputError(fmt::format("{}: {}: unknown key", src, key));
    }
  }
  CameraModel c;
  if (root["image_width"].empty() || root["image_height"].empty()) {
    throw InputError(fmt::format("{}: image_width/image_height: missing", src));
  }
  c.width = static_cast<int>(root["image_width"]);
  c.height = static_cast<int>(root["image_height"]);
  if (!root["camera_name"].empty()) c.name = static_cast<std::string>(root["camera_name"]);
  cv::Mat k, d;
  root["camera_matrix"] >> k;
  root["distortion_coefficients"] >> d;
  if (k.rows != 3 || k.cols != 3)
    throw InputError(fmt::format("{}: camera_matrix: expected 3x3", src));
  if (d.empty()) throw InputError(fmt::format("{}: distortion_coefficients: missing", src));
  k.convertTo(k, CV_64F);
  d.convertTo(d, CV_64F);
  c.fx = k.at<double>(0, 0);
  c.skew = k.at<double>(0, 1);
  c.cx = k.at<double>(0, 2);
  c.fy = k.at<double>(1, 1);
  c.cy = k.at<double>(1, 2);
  std::vector<double> coeffs(d.begin<double>(), d.end<double>());
  if (!root["distortion_model"].empty()) {
    c.model = parse_distortion_model(static_cast<std::string>(root["distortion_model"]));
  } else {
    c.model =
        coeffs.size() >= 8 ? DistortionModel::rational_polynomial : DistortionModel::plumb_bob;
  }
  if (c.model == DistortionModel::plumb_bob && coeffs.size() == 4) coeffs.push_back(0.0);
  if (coeffs.size() != coefficient_count(c.model)) {
    throw InputError(fmt::format("{}: distortion_coefficients: {} needs {}, found {}", src,
                                 to_string(c.model), coefficient_count(c.model), coeffs.size()));
  }
  c.distortion = coeffs;
  return c;
}

}  // namespace

CameraFormat parse_camera_format(const std::string& name) {
  if (name == "ros") return CameraFormat::ros;
  if (name == "camera_info") return CameraFormat::camera_info;
  if (name == "opencv") return CameraFormat::opencv;
  if (name == "kalibr") return CameraFormat::kalibr;
  throw InputError(fmt::format(
      "camera format: unknown ({}); expected ros, camera_info, opencv or kalibr", name));
}

const char* to_string(CameraFormat format) {
  switch (format) {
    case CameraFormat::ros:
      return "ros";
    case CameraFormat::camera_info:
      return "camera_info";
    case CameraFormat::opencv:
      return "opencv";
    case CameraFormat::kalibr:
      return "kalibr";
  }
  return "?";
}

CameraFormat detect_camera_format(const std::string& text, const std::string& source) {
  if (text.rfind("%YAML", 0) == 0 || text.find("!!opencv-matrix") != std::string::npos) {
    return CameraFormat::opencv;
  }
  const YAML::Node doc = hal::parse_yaml(text, source);
  if (!doc.IsMap()) throw InputError(fmt::format("{}: not a camera calibration file", source));
  if (doc["camera_matrix"]) return CameraFormat::ros;
  if (doc["K"]) return CameraFormat::camera_info;
  if (doc.size() > 0 && doc.begin()->second.IsMap() && doc.begin()->second["intrinsics"]) {
    return CameraFormat::kalibr;
  }
  throw InputError(fmt::format(
      "{}: not a camera calibration file (no camera_matrix, K or camN.intrinsics)", source));
}

CameraModel parse_camera(const std::string& text, const std::string& source,
                         const std::string& entry) {
  const CameraFormat format = detect_camera_format(text, source);
  CameraModel camera;
  if (format == CameraFormat::opencv) {
    camera = parse_opencv(text, source);
  } else {
    hal::YamlMap doc = yaml_document(text, source);
    if (format == CameraFormat::ros) camera = parse_ros(doc);
    if (format == CameraFormat::camera_info) camera = parse_camera_info(doc);
    if (format == CameraFormat::kalibr) camera = parse_kalibr(doc, entry);
  }
  camera.validate(source);
  return camera;
}

CameraModel read_camera(const std::filesystem::path& path, const std::string& entry) {
  return parse_camera(hal::read_config_file(path), path.string(), entry);
}

std::string write_camera(const CameraModel& c, CameraFormat format) {
  c.validate("camera");
  const auto k = k_row_major(c);
  switch (format) {
    case CameraFormat::ros: {
      const std::vector<double> p = {c.fx, c.skew, c.cx, 0, 0, c.fy, c.cy, 0, 0, 0, 1, 0};
      return fmt::format(
          "image_width: {}\nimage_height: {}\ncamera_name: {}\ncamera_matrix:\n  rows: 3\n  "
          "cols: 3\n  data: [{}]\ndistortion_model: {}\ndistortion_coefficients:\n  rows: 1\n  "
          "cols: {}\n  data: [{}]\nrectification_matrix:\n  rows: 3\n  cols: 3\n  data: [1, 0, "
          "0, 0, 1, 0, 0, 0, 1]\nprojection_matrix:\n  rows: 3\n  cols: 4\n  data: [{}]\n",
          c.width, c.height, c.name, numbers(k), to_string(c.model), c.distortion.size(),
          numbers(c.distortion), numbers(p));
    }
    case CameraFormat::camera_info:
      return fmt::format("width: {}\nheight: {}\ndistortion_model: {}\nD: [{}]\nK: [{}]\n", c.width,
                         c.height, to_string(c.model), numbers(c.distortion), numbers(k));
    case CameraFormat::opencv: {
      cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
      fs << "image_width" << c.width << "image_height" << c.height << "camera_name" << c.name
         << "distortion_model" << std::string(to_string(c.model)) << "camera_matrix"
         << cv::Mat(c.camera_matrix()) << "distortion_coefficients"
         << cv::Mat(c.distortion).reshape(1, 1);
      return fs.releaseAndGetString();
    }
    case CameraFormat::kalibr: {
      if (c.model == DistortionModel::rational_polynomial ||
          (c.model == DistortionModel::plumb_bob && c.distortion[4] != 0.0)) {
        throw InputError(
            "kalibr: a camchain holds radtan (k1 k2 p1 p2) or equidistant only; this model has "
            "k3 or rational coefficients");
      }
      if (c.skew != 0.0) throw InputError("kalibr: a camchain has no skew; this camera has one");
      const std::vector<double> d(c.distortion.begin(), c.distortion.begin() + 4);
      return fmt::format(
          "cam0:\n  camera_model: pinhole\n  intrinsics: [{}]\n  distortion_model: {}\n  "
          "distortion_coeffs: [{}]\n  resolution: [{}, {}]\n",
          numbers({c.fx, c.fy, c.cx, c.cy}),
          c.model == DistortionModel::equidistant ? "equidistant" : "radtan", numbers(d), c.width,
          c.height);
    }
  }
  return {};
}

}  // namespace zeus::calibration
