// zeus-camera-sim: a network camera on the bench. Serves a moving synthetic scene as MJPEG over
// HTTP (multipart/x-mixed-replace, what many IP cameras speak) on 127.0.0.1, so the camera
// driver reads it unchanged through its http:// source (OpenCV + FFmpeg).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <thread>
#include <vector>

#include "zeus/sim_camera/mjpeg_server.hpp"
#include "zeus/sim_camera/synthetic_scene.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop = true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Simulated camera: MJPEG over HTTP on loopback with a moving synthetic scene"};
  std::uint16_t port = 8090;
  int width = 640, height = 480, quality = 85;
  double rate_hz = 20, duration_s = 0;
  app.add_option("--port", port, "TCP port on 127.0.0.1 (stream at /stream.mjpg)");
  app.add_option("--width", width, "pixels")->check(CLI::Range(64, 4096));
  app.add_option("--height", height, "pixels")->check(CLI::Range(64, 4096));
  app.add_option("--rate", rate_hz, "frames per second")->check(CLI::Range(0.5, 120.0));
  app.add_option("--quality", quality, "JPEG quality")->check(CLI::Range(10, 100));
  app.add_option("--duration", duration_s, "seconds, 0 = until SIGINT/SIGTERM")
      ->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGPIPE, SIG_IGN);

  std::unique_ptr<zeus::sim_camera::MjpegServer> server;
  try {
    server = std::make_unique<zeus::sim_camera::MjpegServer>(port);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  spdlog::info("camera {}x{} at {} Hz: {}", width, height, rate_hz, server->url());
  const auto start = std::chrono::steady_clock::now();
  const auto period = std::chrono::duration<double>(1.0 / rate_hz);
  std::uint64_t index = 0;
  std::vector<std::uint8_t> jpeg;
  while (!g_stop) {
    const auto due = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 period * static_cast<double>(index));
    // Accept while waiting for the next frame time.
    while (std::chrono::steady_clock::now() < due && !g_stop) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          due - std::chrono::steady_clock::now());
      const std::size_t before = server->viewers();
      server->accept_viewers(static_cast<int>(std::max<std::int64_t>(left.count(), 1)));
      if (server->viewers() != before) spdlog::info("viewer connected ({} now)", server->viewers());
    }
    if (duration_s > 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >
            duration_s)
      break;
    const cv::Mat frame = zeus::sim_camera::render_frame(index, width, height, rate_hz);
    cv::imencode(".jpg", frame, jpeg, {cv::IMWRITE_JPEG_QUALITY, quality});
    const std::size_t before = server->viewers();
    server->send_frame(jpeg);
    if (server->viewers() < before) spdlog::info("viewer gone ({} left)", server->viewers());
    ++index;
  }
  spdlog::info("stopped after {} frames", index);
  return 0;
}
