// zeus-camera-sim: a network camera on the bench. Serves a moving synthetic scene as MJPEG over
// HTTP (multipart/x-mixed-replace, what many IP cameras speak) on 127.0.0.1, so the camera
// driver reads it unchanged through its http:// source (OpenCV + FFmpeg).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <opencv2/imgcodecs.hpp>
#include <thread>
#include <vector>

#include "zeus/sim_camera/synthetic_scene.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop = true;
}

bool send_all(int fd, const void* data, std::size_t size) {
  const auto* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::send(fd, p, size, MSG_NOSIGNAL);
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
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

  const int listener = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  const int one = 1;
  ::setsockopt(listener, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(port);
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);  // bench safety: loopback only
  if (::bind(listener, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
      ::listen(listener, 8) != 0) {
    spdlog::error("127.0.0.1:{}: {}", port, std::strerror(errno));
    return 1;
  }
  spdlog::info("camera {}x{} at {} Hz: http://127.0.0.1:{}/stream.mjpg", width, height, rate_hz,
               port);
  std::vector<int> clients;
  const auto start = std::chrono::steady_clock::now();
  const auto period = std::chrono::duration<double>(1.0 / rate_hz);
  std::uint64_t index = 0;
  std::vector<std::uint8_t> jpeg;
  while (!g_stop) {
    const auto due = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 period * static_cast<double>(index));
    // Accept while waiting for the next frame time.
    while (std::chrono::steady_clock::now() < due && !g_stop) {
      pollfd fd{listener, POLLIN, 0};
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          due - std::chrono::steady_clock::now());
      if (::poll(&fd, 1, static_cast<int>(std::max<std::int64_t>(left.count(), 1))) <= 0) continue;
      const int client = ::accept4(listener, nullptr, nullptr, SOCK_CLOEXEC);
      if (client < 0) continue;
      timeval timeout{1, 0};  // a stuck viewer must not stall the others
      ::setsockopt(client, SOL_SOCKET, SO_SNDTIMEO, &timeout, sizeof timeout);
      char request[2048];
      (void)::recv(client, request, sizeof request, MSG_DONTWAIT);  // any GET serves the stream
      const std::string header =
          "HTTP/1.0 200 OK\r\nCache-Control: no-cache\r\nConnection: close\r\n"
          "Content-Type: multipart/x-mixed-replace; boundary=zeusframe\r\n\r\n";
      if (send_all(client, header.data(), header.size())) {
        clients.push_back(client);
        spdlog::info("viewer connected ({} now)", clients.size());
      } else {
        ::close(client);
      }
    }
    if (duration_s > 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >
            duration_s)
      break;
    const cv::Mat frame = zeus::sim_camera::render_frame(index, width, height, rate_hz);
    cv::imencode(".jpg", frame, jpeg, {cv::IMWRITE_JPEG_QUALITY, quality});
    const std::string part = "--zeusframe\r\nContent-Type: image/jpeg\r\nContent-Length: " +
                             std::to_string(jpeg.size()) + "\r\n\r\n";
    for (auto it = clients.begin(); it != clients.end();) {
      if (send_all(*it, part.data(), part.size()) && send_all(*it, jpeg.data(), jpeg.size()) &&
          send_all(*it, "\r\n", 2)) {
        ++it;
      } else {
        ::close(*it);
        it = clients.erase(it);
        spdlog::info("viewer gone ({} left)", clients.size());
      }
    }
    ++index;
  }
  for (int client : clients) ::close(client);
  ::close(listener);
  spdlog::info("stopped after {} frames", index);
  return 0;
}
