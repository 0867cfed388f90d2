#include "capture.hpp"

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <fstream>
#include <iostream>
#include <mutex>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "zeus/calibration/camera_board.hpp"
#include "zeus/calibration/capture.hpp"
#include "zeus/calibration/corners.hpp"
#include "zeus/calibration/error.hpp"
#include "zeus/calibration/result_io.hpp"
#include "zeus/client/client.hpp"
#include "zeus/interface/topics.hpp"

namespace zeus::calibration {
namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop = true;
}

std::int64_t stamp_ns(const interface::Header& h) {
  return static_cast<std::int64_t>(h.stamp.sec) * 1'000'000'000 + h.stamp.nanosec;
}

// The newest sample of a stream, converted on the DDS thread, taken by the capture loop.
template <class T>
struct Latest {
  std::mutex mutex;
  T value;
  std::int64_t stamp = 0;
  std::uint64_t serial = 0;
  std::string error;
  std::string frame_id;  // the stream's header.frame_id: the frame the calibration joins
  void put(T v, std::int64_t s, const char* frame) {
    std::lock_guard lock(mutex);
    value = std::move(v);
    stamp = s;
    frame_id = frame != nullptr ? frame : "";
    ++serial;
  }
  std::string frame() {
    std::lock_guard lock(mutex);
    return frame_id;
  }
  // The sample into `out` and its stamp into `out_stamp` when it is newer than the one of
  // serial `seen` (which it then becomes); false, and nothing touched, when it is not.
  bool take_if_newer(std::uint64_t& seen, T& out, std::int64_t& out_stamp) {
    std::lock_guard lock(mutex);
    if (serial == seen) return false;
    seen = serial;
    out = value;
    out_stamp = stamp;
    return true;
  }
};

cv::Mat to_mat(const interface::Image& m) {
  const std::string encoding = m.encoding ? m.encoding : "";
  int type = CV_8UC3;
  if (encoding == "mono8") type = CV_8UC1;
  if (encoding != "bgr8" && encoding != "rgb8" && encoding != "mono8") {
    throw InputError(fmt::format("image encoding {} (expected bgr8, rgb8 or mono8)", encoding));
  }
  const std::size_t bytes = static_cast<std::size_t>(m.step) * m.height;
  if (m.data._length < bytes || m.step < m.width * (type == CV_8UC1 ? 1u : 3u)) {
    throw InputError(fmt::format("image of {}x{} with step {} carries {} bytes", m.width, m.height,
                                 m.step, m.data._length));
  }
  const cv::Mat view(static_cast<int>(m.height), static_cast<int>(m.width), type,
                     const_cast<std::uint8_t*>(m.data._buffer), m.step);
  cv::Mat out;
  if (encoding == "rgb8") {
    cv::cvtColor(view, out, cv::COLOR_RGB2BGR);
  } else {
    out = view.clone();
  }
  return out;
}

Cloud to_cloud(const interface::PointCloud2& m, const std::string& topic) {
  std::vector<CloudField> fields;
  for (std::uint32_t i = 0; i < m.fields._length; ++i) {
    const auto& f = m.fields._buffer[i];
    fields.push_back({f.name ? f.name : "", f.offset, f.datatype});
  }
  const std::size_t count = static_cast<std::size_t>(m.width) * m.height;
  if (m.point_step == 0 || m.data._length < count * m.point_step) {
    throw InputError(fmt::format("{}: {} points of {} bytes in {} bytes", topic, count,
                                 m.point_step, m.data._length));
  }
  return cloud_from_fields(m.data._buffer, count, m.point_step, fields, topic);
}

}  // namespace

int run_capture(const CaptureSettings& s) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  client::Client car({.name = "zeus-calib capture"});
  Latest<cv::Mat> image;
  Latest<Cloud> cloud;
  const auto image_stream = car.image(s.camera, [&](const interface::Image& m) {
    try {
      image.put(to_mat(m), stamp_ns(m.header), m.header.frame_id);
    } catch (const std::exception& e) {
      std::lock_guard lock(image.mutex);
      image.error = e.what();
    }
  });
  const std::string cloud_topic = interface::topics::point_cloud(s.lidar);
  const auto cloud_stream = car.point_cloud(s.lidar, [&](const interface::PointCloud2& m) {
    try {
      cloud.put(to_cloud(m, cloud_topic), stamp_ns(m.header), m.header.frame_id);
    } catch (const std::exception& e) {
      std::lock_guard lock(cloud.mutex);
      cloud.error = e.what();
    }
  });
  std::cout << fmt::format("capture: {} and {} into {}; hold the board still in each pose\n",
                           image_stream->topic(), cloud_stream->topic(), s.out.string());
  if (s.intrinsics) {
    std::filesystem::create_directories(s.out);
    std::filesystem::copy_file(s.intrinsics_file, s.out / s.intrinsics_file.filename(),
                               std::filesystem::copy_options::overwrite_existing);
  }

  const auto start = std::chrono::steady_clock::now();
  std::uint64_t image_seen = 0, cloud_seen = 0;
  std::vector<cv::Point2d> last_corners, saved_corners;
  cv::Mat steady_image;
  std::int64_t steady_image_stamp = 0;
  Cloud last_cloud;
  bool cloud_steady = false, moved_since_save = true;
  std::vector<CameraBoard> boards;
  int saved = 0;
  std::string last_status;
  auto status = [&](const std::string& text) {
    if (text != last_status) std::cout << "  " << text << "\n" << std::flush;
    last_status = text;
  };
  while (!g_stop && saved < s.count) {
    if (s.timeout_s > 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >
            s.timeout_s) {
      std::cerr << fmt::format(
          "zeus-calib capture: {} of {} pairs after {:.0f} s ({} images, {} clouds received{})\n",
          saved, s.count, s.timeout_s, image_stream->received(), cloud_stream->received(),
          image.error.empty() && cloud.error.empty()
              ? ""
              : "; " + (image.error.empty() ? cloud.error : image.error));
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    cv::Mat frame;
    std::int64_t frame_stamp = 0;
    image.take_if_newer(image_seen, frame, frame_stamp);
    if (!frame.empty()) {
      const auto found = detect_corners(frame, s.board);
      if (!found.found) {
        status("image: no board (" + found.reason + ")");
        last_corners.clear();
        steady_image = cv::Mat();
      } else {
        if (!saved_corners.empty() && !corners_agree(found.corners, saved_corners, 20.0)) {
          moved_since_save = true;
        }
        if (corners_agree(found.corners, last_corners, s.steady_px)) {
          steady_image = frame;
          steady_image_stamp = frame_stamp;
        } else {
          steady_image = cv::Mat();
          status("image: the board is moving");
        }
        last_corners = found.corners;
      }
    }
    Cloud scan;
    std::int64_t scan_stamp = 0;
    cloud.take_if_newer(cloud_seen, scan, scan_stamp);
    if (!scan.points.empty()) {
      std::string why;
      cloud_steady =
          !last_cloud.points.empty() &&
          clouds_agree(scan, last_cloud, s.steady_m, 20 + scan.points.size() / 2000, why);
      if (!cloud_steady && !last_cloud.points.empty())
        status("cloud: the scene moved (" + why + ")");
      last_cloud = std::move(scan);
      if (cloud_steady && !steady_image.empty() && moved_since_save &&
          std::abs(scan_stamp - steady_image_stamp) <=
              static_cast<std::int64_t>(s.max_skew_s * 1e9)) {
        const std::string name = fmt::format("pose{}", saved + 1);
        save_pair(s.out, name, steady_image, last_cloud);
        // The frames the pairs join, so `extrinsics` names them in its result (zeusd's entry).
        const SensorFrames frames{image.frame(), cloud.frame()};
        if (frames.known()) {
          std::ofstream(s.out / "frames.yaml") << capture_frames_yaml(frames);
        }
        ++saved;
        saved_corners = last_corners;
        moved_since_save = false;
        std::cout << fmt::format("\a{} saved ({} of {}): {} corners, {} points\n", name, saved,
                                 s.count, last_corners.size(), last_cloud.points.size());
        if (s.intrinsics) {
          std::string reason;
          if (auto b = estimate_camera_board(*s.intrinsics, s.board, last_corners, reason)) {
            boards.push_back(*b);
            std::cout << fmt::format("  board at {:.1f} m\n", b->centre.norm());
          }
          const auto missing = missing_poses(boards);
          if (missing.empty()) std::cout << "  every kind of pose is there\n";
          for (const auto& m : missing) std::cout << "  still missing: " << m << "\n";
        }
        std::cout << std::flush;
      }
    }
  }
  std::cout << fmt::format("{} pairs in {}\n", saved, s.out.string());
  return saved > 0 ? 0 : 1;
}

}  // namespace zeus::calibration
