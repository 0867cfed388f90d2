// zeus-calib: camera intrinsics and camera-LIDAR extrinsics from checkerboard captures.
// Exit status: 0 done (and, for extrinsics/check, trustworthy), 1 bad data or an untrustworthy
// result, 2 bad usage.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/imgcodecs.hpp>

#include "capture.hpp"
#include "zeus/calibration/board.hpp"
#include "zeus/calibration/camera_io.hpp"
#include "zeus/calibration/dataset.hpp"
#include "zeus/calibration/error.hpp"
#include "zeus/calibration/extrinsics.hpp"
#include "zeus/calibration/intrinsics.hpp"
#include "zeus/calibration/overlay.hpp"
#include "zeus/calibration/result_io.hpp"

namespace zc = zeus::calibration;
namespace fs = std::filesystem;

namespace {

constexpr const char* kVersion = "0.1.0";

struct BoardFlags {
  std::string file, inner, square, size, offset;
  void add(CLI::App* app) {
    app->add_option("--board", file, "board spec YAML (inner_corners, square_size_m, ...)");
    app->add_option("--inner", inner, "inner corners COLSxROWS, e.g. 7x5");
    app->add_option("--square", square, "square size in metres, e.g. 0.095");
    app->add_option("--board-size", size,
                    "backing board in metres, in the order of --inner, e.g. 0.85x0.61");
    app->add_option("--pattern-offset", offset,
                    "pattern centre minus board centre in metres, XxY (default 0x0)");
  }
  zc::BoardSpec spec() const {
    if (!file.empty()) {
      if (!inner.empty() || !square.empty() || !size.empty() || !offset.empty()) {
        throw CLI::ValidationError("--board", "give the board as a file or as flags, not both");
      }
      return zc::load_board_yaml(file);
    }
    if (inner.empty() || square.empty()) {
      throw CLI::RequiredError("--board FILE or --inner and --square");
    }
    zc::BoardSpec b;
    std::tie(b.cols, b.rows) = zc::parse_count_pair(inner, "--inner");
    try {
      b.square_m = std::stod(square);
    } catch (const std::exception&) {
      throw zc::InputError(fmt::format("--square: not a number ({})", square));
    }
    if (!size.empty()) std::tie(b.size_x_m, b.size_y_m) = zc::parse_size_pair(size, "--board-size");
    if (!offset.empty()) {
      std::tie(b.offset_x_m, b.offset_y_m) = zc::parse_size_pair(offset, "--pattern-offset");
    }
    b.validate();
    return b;
  }
};

void write_file(const fs::path& path, const std::string& text) {
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  std::ofstream out(path);
  out << text;
  if (!out) throw zc::InputError(fmt::format("{}: cannot write", path.string()));
}

void print_poses(const std::vector<zc::PoseOutcome>& poses) {
  for (const auto& p : poses) {
    if (p.used) {
      std::cout << fmt::format(
          "  {:<10} {:<9} {:>4} pts  plane {:5.1f} mm RMS ({:+5.1f} mean)  edges {:5.1f} mm  "
          "corners {:.2f} px  at {:.1f} m\n",
          p.name, p.how, p.lidar.points.size(), p.plane_rms_m * 1e3, p.plane_mean_m * 1e3,
          p.edge_rms_m * 1e3, p.corner_rms_px, p.camera.distance);
    } else {
      std::cout << fmt::format("  {:<10} skipped: {}\n", p.name, p.reason);
    }
  }
}

void write_overlays(const fs::path& dir, const std::vector<zc::PairFiles>& pairs,
                    const std::vector<zc::PoseInput>& inputs,
                    const std::vector<zc::PoseOutcome>& poses, const zc::CameraModel& camera,
                    const zc::RigidTransform& t) {
  fs::create_directories(dir);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const cv::Mat image = cv::imread(pairs[i].image.string(), cv::IMREAD_COLOR);
    if (image.empty()) continue;
    const cv::Mat out =
        zc::draw_overlay(image, inputs[i].cloud, camera, t, poses[i], &inputs[i].search);
    cv::imwrite((dir / (pairs[i].name + "_overlay.png")).string(), out);
  }
}

struct ExtrinsicFlags {
  std::string camera_file, camera_entry, cloud_suffix;
  int threads = 2;
  double plane_threshold = 0.03;
  double max_sigma_deg = 0.5, max_sigma_mm = 20.0, max_corner_px = 1.0, max_plane_offset_mm = 20.0;
  bool no_edges = false;
  void add(CLI::App* app) {
    app->add_option("--camera", camera_file, "intrinsics (ROS, camera_info, OpenCV or Kalibr YAML)")
        ->required();
    app->add_option("--camera-entry", camera_entry, "camera name inside a multi-camera camchain");
    app->add_option("--cloud-suffix", cloud_suffix,
                    "cloud file = image stem + this suffix (e.g. _full for pose1_full.pcd)");
    app->add_option("--threads", threads, "worker threads")->check(CLI::Range(1, 64));
    app->add_option("--plane-threshold", plane_threshold,
                    "RANSAC inlier distance in metres (about 1.5x the LIDAR's range noise)")
        ->check(CLI::Range(0.001, 0.5));
  }
  zc::ExtrinsicsOptions options() const {
    zc::ExtrinsicsOptions o;
    o.search.plane_threshold_m = plane_threshold;
    o.search.max_rms_m = std::max(plane_threshold, o.search.max_rms_m);
    o.max_sigma_deg = max_sigma_deg;
    o.max_sigma_mm = max_sigma_mm;
    o.max_corner_px = max_corner_px;
    o.max_plane_offset_mm = max_plane_offset_mm;
    o.use_edges = !no_edges;
    return o;
  }
};

void progress_bar(std::size_t done, std::size_t total) {
  const int width = 30;
  const int filled = static_cast<int>(width * done / std::max<std::size_t>(total, 1));
  std::cerr << fmt::format("\r  reading poses [{}{}] {}/{}", std::string(filled, '#'),
                           std::string(width - filled, ' '), done, total)
            << (done == total ? "\n" : "") << std::flush;
}

// CLI11 checks required arguments before unexpected ones, so `zeus-calib --bogus` would only
// say that a subcommand is required and `zeus-calib extrinsics --bogus` that DIR is: the flag
// the user mistyped must be named first. Walks the arguments as CLI11 will (the subcommand
// named first, option values skipped) and returns the first option neither the program nor its
// subcommand knows ("" when there is none) and the command it was given to.
std::pair<std::string, std::string> first_unknown_option(const CLI::App& app, int argc,
                                                         char** argv) {
  const CLI::App* scope = &app;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--") break;
    if (arg.size() < 2 || arg[0] != '-') {
      if (scope == &app) {
        for (const CLI::App* sub : app.get_subcommands({})) {
          if (sub->check_name(arg)) scope = sub;
        }
      }
      continue;
    }
    const auto equals = arg.find('=');
    const bool inline_value = equals != std::string::npos;
    if (inline_value) arg.resize(equals);
    const CLI::Option* opt = scope->get_option_no_throw(arg);
    if (!opt && scope != &app) opt = app.get_option_no_throw(arg);
    if (!opt) return {arg, scope == &app ? "zeus-calib" : "zeus-calib " + scope->get_name()};
    if (!inline_value && opt->get_type_size_max() > 0) ++i;  // its value
  }
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "zeus-calib: camera intrinsics and camera-LIDAR extrinsics from a checkerboard.\n\n"
      "Example:\n"
      "  zeus-calib intrinsics captures/ --inner 7x5 --square 0.095 --model equidistant "
      "--out camera.yaml\n"
      "  zeus-calib extrinsics captures/ --camera camera.yaml --inner 7x5 --square 0.095 "
      "--board-size 0.85x0.61 --out extrinsics.yaml --overlays overlays/\n"
      "  zeus-calib check extrinsics.yaml new_captures/ --camera camera.yaml --board board.yaml\n"
      "  zeus-calib convert extrinsics.yaml --to acfr --out calibration.csv\n"
      "  zeus-calib capture --out captures/ --inner 7x5 --square 0.095 --camera camera.yaml\n\n"
      "Exit status: 0 ok (and trustworthy), 1 bad data or untrustworthy result, 2 usage error.\n"
      "Conventions: docs/calibration.md."};
  app.set_version_flag("--version", std::string("zeus-calib ") + kVersion);
  app.require_subcommand(1);
  app.allow_extras(false);

  // intrinsics
  auto* intr = app.add_subcommand("intrinsics", "camera matrix and distortion from board images");
  std::string intr_dir, intr_out, intr_format = "ros", intr_model = "plumb_bob", intr_coverage;
  BoardFlags intr_board;
  intr->add_option("DIR", intr_dir, "folder of board images (PNG/JPG)")->required();
  intr->add_option("--out", intr_out, "intrinsics file to write")->required();
  intr->add_option("--format", intr_format, "ros, camera_info, opencv or kalibr")
      ->check(CLI::IsMember({"ros", "camera_info", "opencv", "kalibr"}));
  intr->add_option("--model", intr_model, "plumb_bob, rational_polynomial or equidistant")
      ->check(CLI::IsMember({"plumb_bob", "rational_polynomial", "equidistant"}));
  intr->add_option("--coverage", intr_coverage, "PNG of where the corners fell in the image");
  intr_board.add(intr);

  // extrinsics
  auto* extr = app.add_subcommand("extrinsics", "camera-LIDAR transform from image+cloud pairs");
  std::string extr_dir, extr_out = "extrinsics.yaml", extr_overlays, extr_csv;
  BoardFlags extr_board;
  ExtrinsicFlags extr_flags;
  extr->add_option("DIR", extr_dir, "folder of pairs: NAME.png + NAME.pcd (or images/, pcd/)")
      ->required();
  extr->add_option("--out", extr_out, "result YAML");
  extr->add_option("--overlays", extr_overlays, "folder for one overlay PNG per pose");
  extr->add_option("--csv", extr_csv, "also write ACFR's roll,pitch,yaw,x,y,z CSV");
  extr->add_option("--max-sigma-deg", extr_flags.max_sigma_deg,
                   "trust bound on the rotation 1-sigma");
  extr->add_option("--max-sigma-mm", extr_flags.max_sigma_mm,
                   "trust bound on the translation 1-sigma");
  extr->add_option("--max-corner-px", extr_flags.max_corner_px,
                   "trust bound on the mean corner reprojection error");
  extr->add_option("--max-plane-offset-mm", extr_flags.max_plane_offset_mm,
                   "trust bound on each board's LIDAR offset from the camera's plane");
  extr->add_flag("--no-edges", extr_flags.no_edges, "fit the board planes only, not its edges");
  zc::SensorFrames extr_frames;
  std::string extr_entry;
  bool extr_camera_parent = false;
  extr->add_option("--camera-frame", extr_frames.camera,
                   "the camera driver's frame_id in zeusd.yaml (default: DIR/frames.yaml, as "
                   "capture saved it)");
  extr->add_option("--lidar-frame", extr_frames.lidar,
                   "the LIDAR driver's frame_id in zeusd.yaml (default: DIR/frames.yaml)");
  extr->add_option("--zeusd-entry", extr_entry,
                   "also write zeusd's `transforms:` entry taking the result file (needs the "
                   "frames)");
  extr->add_flag("--camera-parent", extr_camera_parent,
                 "in that entry, the camera is the parent (default: the LIDAR is)");
  extr_board.add(extr);
  extr_flags.add(extr);

  // check
  auto* check = app.add_subcommand("check", "score an existing calibration on new pairs");
  std::string check_result, check_dir, check_overlays;
  double check_max_plane_mm = 30.0;
  BoardFlags check_board;
  ExtrinsicFlags check_flags;
  check->add_option("RESULT", check_result, "result YAML or ACFR CSV")->required();
  check->add_option("DIR", check_dir, "folder of new pairs")->required();
  check->add_option("--overlays", check_overlays, "folder for overlay PNGs");
  check->add_option("--max-plane-mm", check_max_plane_mm,
                    "largest mean board offset from the camera's plane still accepted");
  check_board.add(check);
  check_flags.add(check);

  // capture
  auto* capt = app.add_subcommand("capture", "save image+cloud pairs from zeusd's live streams");
  zc::CaptureSettings capture;
  std::string capture_out, capture_intrinsics;
  BoardFlags capture_board;
  capt->add_option("--out", capture_out, "folder for NAME.png + NAME.pcd pairs")->required();
  capt->add_option("--camera-name", capture.camera, "zeusd's camera (rt/zeus/camera/NAME/...)");
  capt->add_option("--lidar-name", capture.lidar, "zeusd's LIDAR (rt/zeus/lidar/NAME/points)");
  capt->add_option("--camera", capture_intrinsics,
                   "intrinsics, for the hints on missing poses (copied into --out)");
  capt->add_option("--count", capture.count, "pairs to save, then stop")
      ->check(CLI::Range(1, 1000));
  capt->add_option("--timeout", capture.timeout_s, "seconds, 0 = until interrupted")
      ->check(CLI::Range(0.0, 1e6));
  capt->add_option("--steady-px", capture.steady_px,
                   "corners of two consecutive images agree within this");
  capt->add_option("--steady-m", capture.steady_m,
                   "two consecutive clouds agree within this (per cell's mean range)");
  capture_board.add(capt);

  // convert
  auto* conv = app.add_subcommand("convert", "between intrinsics formats or transform forms");
  std::string conv_in, conv_out, conv_to;
  bool conv_invert = false;
  conv->add_option("IN", conv_in, "intrinsics file, result YAML or ACFR CSV")->required();
  conv->add_option(
          "--to", conv_to,
          "ros, camera_info, opencv, kalibr (intrinsics); yaml, acfr, matrix (transforms); zeusd "
          "(zeusd's transforms: entry taking IN, a result file naming its frames)")
      ->required()
      ->check(CLI::IsMember(
          {"ros", "camera_info", "opencv", "kalibr", "yaml", "acfr", "matrix", "zeusd"}));
  conv->add_option("--out", conv_out, "file to write (default: standard output)");
  conv->add_flag("--invert", conv_invert, "swap the transform's direction (camera<->LIDAR)");
  zc::SensorFrames conv_frames;
  bool conv_camera_parent = false;
  conv->add_option("--camera-frame", conv_frames.camera,
                   "the camera driver's frame_id, written into a yaml result (default: IN's)");
  conv->add_option("--lidar-frame", conv_frames.lidar,
                   "the LIDAR driver's frame_id, written into a yaml result (default: IN's)");
  conv->add_flag("--camera-parent", conv_camera_parent,
                 "--to zeusd: the camera is the parent (default: the LIDAR is)");

  if (const auto [unknown, command] = first_unknown_option(app, argc, argv); !unknown.empty()) {
    std::cerr << fmt::format("{}: unknown option {} ({} --help lists the options)\n", command,
                             unknown, command);
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  try {
    if (intr->parsed()) {
      const auto board = intr_board.spec();
      const auto pairs = zc::find_pairs(intr_dir, "", false);
      std::vector<zc::View> views;
      cv::Size size;
      for (const auto& p : pairs) {
        zc::View v;
        v.name = p.name;
        const cv::Mat image = cv::imread(p.image.string(), cv::IMREAD_GRAYSCALE);
        if (image.empty()) {
          v.rejected = "not a readable image";
        } else if (size.area() != 0 && image.size() != size) {
          v.rejected = fmt::format("{}x{}, the other images are {}x{}", image.cols, image.rows,
                                   size.width, size.height);
        } else {
          size = image.size();
          const auto found = zc::detect_corners(image, board);
          if (found.found) {
            v.corners = found.corners;
          } else {
            v.rejected = found.reason;
          }
        }
        views.push_back(std::move(v));
      }
      zc::IntrinsicsOptions options;
      options.model = zc::parse_distortion_model(intr_model);
      auto result = zc::calibrate_intrinsics(views, board, size, options);
      result.camera.name = fs::path(intr_dir).filename().string();
      write_file(intr_out, zc::write_camera(result.camera, zc::parse_camera_format(intr_format)));
      std::cout << fmt::format("{} of {} views used, {:.3f} px RMS; wrote {}\n", result.used,
                               result.views.size(), result.rms_px, intr_out);
      for (const auto& v : result.views) {
        if (v.rejected.empty()) {
          std::cout << fmt::format("  {:<12} {:.3f} px\n", v.name, v.rms_px);
        } else {
          std::cout << fmt::format("  {:<12} rejected: {}\n", v.name, v.rejected);
        }
      }
      if (!intr_coverage.empty()) {
        cv::imwrite(intr_coverage, zc::coverage_image(result.views, size));
        std::cout << "coverage: " << intr_coverage << "\n";
      }
      return 0;
    }

    if (extr->parsed() || check->parsed()) {
      const bool is_check = check->parsed();
      if (!is_check) {
        // The frames: the flags, else what capture saved beside the pairs.
        const zc::SensorFrames captured = zc::read_capture_frames(extr_dir);
        if (extr_frames.camera.empty()) extr_frames.camera = captured.camera;
        if (extr_frames.lidar.empty()) extr_frames.lidar = captured.lidar;
        if (!extr_entry.empty() && !extr_frames.known()) {
          throw CLI::ValidationError("--zeusd-entry",
                                     "needs --camera-frame and --lidar-frame (the frame_id of "
                                     "zeusd's camera and LIDAR drivers, by default their names)");
        }
      }
      const auto& bf = is_check ? check_board : extr_board;
      const auto& ef = is_check ? check_flags : extr_flags;
      const auto board = bf.spec();
      const auto camera = zc::read_camera(ef.camera_file, ef.camera_entry);
      const auto pairs = zc::find_pairs(is_check ? check_dir : extr_dir, ef.cloud_suffix, true);
      const auto options = ef.options();
      std::cout << fmt::format("{} pairs, board {}, camera {} {}x{}\n", pairs.size(),
                               board.describe(), zc::to_string(camera.model), camera.width,
                               camera.height);
      auto inputs = zc::load_poses(pairs, camera, board, options, {}, ef.threads,
                                   [&](std::size_t done) { progress_bar(done, pairs.size()); });
      if (is_check) {
        const auto acfr = zc::read_acfr_estimate(check_result);
        if (acfr) std::cout << check_result << ": " << zc::describe(*acfr) << "\n";
        const auto t = acfr ? zc::transform_of_acfr(acfr->value) : zc::read_transform(check_result);
        const auto poses = zc::score_extrinsics(inputs, camera, board, t, options);
        print_poses(poses);
        if (!check_overlays.empty()) {
          write_overlays(check_overlays, pairs, inputs, poses, camera, t);
        }
        int scored = 0, bad = 0;
        for (const auto& p : poses) {
          if (!p.used) continue;
          ++scored;
          if (std::abs(p.plane_mean_m) * 1e3 > check_max_plane_mm) ++bad;
        }
        std::cout << fmt::format("{} poses scored, {} with the board more than {:.0f} mm off\n",
                                 scored, bad, check_max_plane_mm);
        if (scored == 0) {
          std::cerr << "zeus-calib: no pose could be scored\n";
          return 1;
        }
        return bad == 0 ? 0 : 1;
      }
      const auto result = zc::calibrate_extrinsics(inputs, camera, board, options);
      write_file(extr_out, zc::result_to_yaml(result, kVersion, extr_frames));
      if (!extr_csv.empty()) write_file(extr_csv, zc::acfr_csv(result.camera_lidar));
      print_poses(result.poses);
      const Eigen::Vector3d sr = result.sigma_rotation_deg(), st = result.sigma_translation_mm();
      const auto lc = result.camera_lidar.inverse();
      std::cout << fmt::format(
          "{} of {} poses used ({} boards found by segmentation, {} where the camera saw "
          "them); mean corner error {:.3f} px\n",
          result.used, result.poses.size(), result.segmented, result.used - result.segmented,
          result.mean_corner_rms_px);
      std::cout << fmt::format(
          "camera origin in the LIDAR frame: [{:.4f}, {:.4f}, {:.4f}] m; 1-sigma {:.2f}/{:.2f}/"
          "{:.2f} deg, {:.1f}/{:.1f}/{:.1f} mm\n",
          lc.translation.x(), lc.translation.y(), lc.translation.z(), sr.x(), sr.y(), sr.z(),
          st.x(), st.y(), st.z());
      if (!result.range_walk.empty()) std::cout << result.range_walk << "\n";
      for (const auto& w : result.warnings) std::cout << "warning: " << w << "\n";
      std::cout << "wrote " << extr_out << "\n";
      if (extr_frames.known()) {
        const std::string entry = zc::zeusd_entry(extr_out, extr_frames, extr_camera_parent);
        if (!extr_entry.empty()) {
          write_file(extr_entry, entry);
          std::cout << "zeusd entry: " << extr_entry << "\n";
        }
        std::cout << entry;
      } else {
        std::cout << "frames not known (no --camera-frame/--lidar-frame, no frames.yaml): the "
                     "result names none, so zeusd cannot take it with `from:`\n";
      }
      if (!extr_overlays.empty()) {
        write_overlays(extr_overlays, pairs, inputs, result.poses, camera, result.camera_lidar);
        std::cout << "overlays: " << extr_overlays << "\n";
      }
      std::cout << "trust: " << result.trust << "\n";
      return result.trustworthy ? 0 : 1;
    }

    if (capt->parsed()) {
      capture.out = capture_out;
      capture.board = capture_board.spec();
      if (!capture_intrinsics.empty()) {
        capture.intrinsics = zc::read_camera(capture_intrinsics);
        capture.intrinsics_file = capture_intrinsics;
      }
      return zc::run_capture(capture);
    }

    if (conv->parsed()) {
      std::string text;
      const bool to_camera = conv_to == "ros" || conv_to == "camera_info" || conv_to == "opencv" ||
                             conv_to == "kalibr";
      if (to_camera) {
        if (conv_invert) throw CLI::ValidationError("--invert", "applies to transforms only");
        text = zc::write_camera(zc::read_camera(conv_in), zc::parse_camera_format(conv_to));
      } else {
        const auto acfr = zc::read_acfr_estimate(conv_in);
        // stderr: without --out the converted text goes to stdout on its own.
        if (acfr) std::cerr << conv_in << ": " << zc::describe(*acfr) << "\n";
        auto t = acfr ? zc::transform_of_acfr(acfr->value) : zc::read_transform(conv_in);
        if (conv_invert) t = t.inverse();
        zc::SensorFrames frames = zc::read_frames(conv_in);
        if (conv_invert) std::swap(frames.camera, frames.lidar);  // the roles swap with it
        if (!conv_frames.camera.empty()) frames.camera = conv_frames.camera;
        if (!conv_frames.lidar.empty()) frames.lidar = conv_frames.lidar;
        if (conv_to == "yaml") text = zc::transform_to_yaml(t, frames);
        if (conv_to == "zeusd") {
          if (conv_invert || !conv_frames.camera.empty() || !conv_frames.lidar.empty()) {
            throw CLI::ValidationError("--to zeusd",
                                       "takes IN as it is (its own frames): convert it --to yaml "
                                       "with the frames first");
          }
          text = zc::zeusd_entry(conv_in, frames, conv_camera_parent);
        }
        if (conv_to == "acfr") text = zc::acfr_csv(t);
        if (conv_to == "matrix") {
          const Eigen::Matrix4d m = t.matrix();
          for (int r = 0; r < 4; ++r) {
            text +=
                fmt::format("{:.9f} {:.9f} {:.9f} {:.9f}\n", m(r, 0), m(r, 1), m(r, 2), m(r, 3));
          }
        }
      }
      if (conv_out.empty()) {
        std::cout << text;
      } else {
        write_file(conv_out, text);
      }
      return 0;
    }
  } catch (const CLI::ParseError& e) {
    std::cerr << "zeus-calib: " << e.what() << "\n";
    return 2;
  } catch (const zc::InputError& e) {
    std::cerr << "zeus-calib: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "zeus-calib: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
