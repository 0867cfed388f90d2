#include "zeus/calibration/dataset.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "zeus/calibration/error.hpp"

namespace zeus::calibration {
namespace fs = std::filesystem;

namespace {

bool is_image(const fs::path& p) {
  auto ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg";
}

bool is_cloud(const fs::path& p) {
  const auto ext = p.extension().string();
  return ext == ".pcd" || ext == ".txt" || ext == ".xyz";
}

// Natural order, so pose2 comes before pose10.
bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) &&
        std::isdigit(static_cast<unsigned char>(b[j]))) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      const auto na = std::stoull(a.substr(i, ie - i));
      const auto nb = std::stoull(b.substr(j, je - j));
      if (na != nb) return na < nb;
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

}  // namespace

std::vector<PairFiles> find_pairs(const fs::path& dir, const std::string& cloud_suffix,
                                  bool need_clouds) {
  if (!fs::is_directory(dir)) throw InputError(fmt::format("{}: not a folder", dir.string()));
  std::vector<fs::path> image_dirs = {dir}, cloud_dirs = {dir};
  for (const char* sub : {"images", "image"}) {
    if (fs::is_directory(dir / sub)) image_dirs.push_back(dir / sub);
  }
  for (const char* sub : {"pcd", "clouds", "cloud"}) {
    if (fs::is_directory(dir / sub)) cloud_dirs.push_back(dir / sub);
  }
  std::map<std::string, fs::path> clouds;
  for (const auto& d : cloud_dirs) {
    for (const auto& e : fs::directory_iterator(d)) {
      if (e.is_regular_file() && is_cloud(e.path())) clouds[e.path().stem().string()] = e.path();
    }
  }
  std::vector<PairFiles> pairs;
  for (const auto& d : image_dirs) {
    for (const auto& e : fs::directory_iterator(d)) {
      if (!e.is_regular_file() || !is_image(e.path())) continue;
      PairFiles p;
      p.name = e.path().stem().string();
      p.image = e.path();
      const auto c = clouds.find(p.name + cloud_suffix);
      if (c != clouds.end()) p.cloud = c->second;
      if (need_clouds && p.cloud.empty()) {
        throw InputError(fmt::format(
            "{}: no cloud {}{}.pcd (or .txt) for this image{}", p.image.string(), p.name,
            cloud_suffix, cloud_suffix.empty() ? "; name a suffix with --cloud-suffix" : ""));
      }
      pairs.push_back(std::move(p));
    }
  }
  if (pairs.empty()) throw InputError(fmt::format("{}: no PNG or JPG images", dir.string()));
  std::sort(pairs.begin(), pairs.end(),
            [](const PairFiles& a, const PairFiles& b) { return natural_less(a.name, b.name); });
  return pairs;
}

std::vector<PoseInput> load_poses(const std::vector<PairFiles>& pairs, const CameraModel& camera,
                                  const BoardSpec& board, const ExtrinsicsOptions& options,
                                  const DetectionOptions& detection, int threads,
                                  const std::function<void(std::size_t)>& progress) {
  std::vector<PoseInput> poses(pairs.size());
  std::atomic<std::size_t> next{0}, done{0};
  auto work = [&] {
    for (std::size_t i = next++; i < pairs.size(); i = next++) {
      auto& pose = poses[i];
      pose.name = pairs[i].name;
      try {
        const cv::Mat image = cv::imread(pairs[i].image.string(), cv::IMREAD_GRAYSCALE);
        if (image.empty()) {
          pose.skipped = fmt::format("{}: not a readable image", pairs[i].image.string());
        } else if (image.cols != camera.width || image.rows != camera.height) {
          pose.skipped = fmt::format("image is {}x{}, the camera calibration is for {}x{}",
                                     image.cols, image.rows, camera.width, camera.height);
        } else {
          const auto found = detect_corners(image, board, detection);
          if (!found.found) {
            pose.skipped = "image: " + found.reason;
          } else {
            std::string why;
            auto cam = estimate_camera_board(camera, board, found.corners, why);
            if (!cam) {
              pose.skipped = "image: " + why;
            } else {
              pose.camera = *cam;
              pose.camera_ok = true;
            }
          }
        }
        if (!pairs[i].cloud.empty()) {
          pose.cloud = load_cloud(pairs[i].cloud);
          if (pose.camera_ok)
            pose.search = find_board_candidates(pose.cloud, board, options.search);
        }
      } catch (const std::exception& e) {
        pose.skipped = e.what();
        pose.camera_ok = false;
      }
      if (progress) progress(++done);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::max(threads, 1); ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  return poses;
}

}  // namespace zeus::calibration
