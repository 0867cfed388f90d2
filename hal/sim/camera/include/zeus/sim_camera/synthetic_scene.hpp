// Synthetic camera frames: a checkerboard scrolling one square per second, a frame counter in
// text, and the counter as 16 black/white 16x16 squares along the top row (bit 15 first) so
// tests can read the frame number back from a JPEG-compressed frame.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>

namespace zeus::sim_camera {

cv::Mat render_frame(std::uint64_t index, int width, int height, double rate_hz);
// Reads the counter back (threshold at mid grey); what render_frame drew modulo 65536.
std::uint16_t read_counter(const cv::Mat& bgr);

}  // namespace zeus::sim_camera
