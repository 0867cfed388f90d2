#include "zeus/sim_camera/synthetic_scene.hpp"

#include <opencv2/imgproc.hpp>
#include <string>

namespace zeus::sim_camera {

constexpr int kBit = 16;

cv::Mat render_frame(std::uint64_t index, int width, int height, double rate_hz) {
  cv::Mat image(height, width, CV_8UC3);
  const int square = std::max(8, height / 8);
  const int shift = static_cast<int>(static_cast<double>(index) * square / std::max(rate_hz, 1.0));
  for (int y = 0; y < height; ++y) {
    auto* row = image.ptr<cv::Vec3b>(y);
    for (int x = 0; x < width; ++x) {
      const bool dark = (((x + shift) / square) + (y / square)) % 2 == 0;
      row[x] = dark ? cv::Vec3b(40, 40, 40) : cv::Vec3b(200, 190, 180);
    }
  }
  const auto counter = static_cast<std::uint16_t>(index & 0xFFFF);
  cv::rectangle(image, {0, 0}, {16 * kBit + 8, kBit + 8}, cv::Scalar(128, 128, 128), cv::FILLED);
  for (int bit = 0; bit < 16; ++bit) {
    const bool one = (counter >> (15 - bit)) & 1;
    cv::rectangle(image, {4 + bit * kBit, 4}, {4 + (bit + 1) * kBit - 1, 4 + kBit - 1},
                  one ? cv::Scalar(255, 255, 255) : cv::Scalar(0, 0, 0), cv::FILLED);
  }
  cv::putText(image, "frame " + std::to_string(index), {8, height - 12}, cv::FONT_HERSHEY_SIMPLEX,
              0.6, cv::Scalar(0, 0, 255), 2);
  return image;
}

std::uint16_t read_counter(const cv::Mat& bgr) {
  std::uint16_t counter = 0;
  for (int bit = 0; bit < 16; ++bit) {
    const cv::Vec3b pixel = bgr.at<cv::Vec3b>(4 + kBit / 2, 4 + bit * kBit + kBit / 2);
    const int grey = (pixel[0] + pixel[1] + pixel[2]) / 3;
    counter = static_cast<std::uint16_t>((counter << 1) | (grey > 128 ? 1 : 0));
  }
  return counter;
}

}  // namespace zeus::sim_camera
