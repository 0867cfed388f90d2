// MJPEG over HTTP (multipart/x-mixed-replace), the stream most IP cameras and zeus-camera-sim
// serve, read natively: one TCP connection, parts framed by their Content-Length, each JPEG
// decoded with OpenCV. Reads time out after 1 s so a silent camera never blocks the driver.
#include "mjpeg_http.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <utility>

namespace zeus::camera {
namespace {

class MjpegHttpSource final : public FrameSource {
 public:
  MjpegHttpSource(std::string uri, int fd) : uri_(std::move(uri)), fd_(fd) {}
  ~MjpegHttpSource() override { ::close(fd_); }

  bool read(cv::Mat& out) override {
    // Find the next part's headers and take its Content-Length.
    std::size_t length = 0;
    while (true) {
      std::string line;
      if (!read_line(line)) return false;
      if (line.empty() && length > 0) break;
      std::string lower = line;
      for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      if (lower.rfind("content-length:", 0) == 0) {
        length = std::strtoul(line.c_str() + 15, nullptr, 10);
        if (length == 0 || length > 64u << 20)
          throw CameraError(uri_ + ": part Content-Length out of range (" + line + ")");
      }
    }
    jpeg_.resize(length);
    if (!read_exact(jpeg_.data(), length)) return false;
    out = cv::imdecode(jpeg_, cv::IMREAD_COLOR);
    if (out.empty()) {
      jpeg_.clear();
      throw CameraError(uri_ + ": part is not a decodable JPEG");
    }
    return true;
  }

  std::vector<std::uint8_t> take_jpeg() override { return std::exchange(jpeg_, {}); }

  bool read_response_header() {
    std::string status;
    if (!read_line(status)) return false;
    if (status.find(" 200") == std::string::npos)
      throw CameraError(uri_ + ": HTTP response '" + status + "'");
    std::string line;
    bool multipart = false;
    while (read_line(line) && !line.empty())
      if (line.find("multipart/x-mixed-replace") != std::string::npos) multipart = true;
    if (!multipart) throw CameraError(uri_ + ": not a multipart/x-mixed-replace (MJPEG) stream");
    return true;
  }

 private:
  bool fill() {
    char chunk[65536];
    const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
    if (n <= 0) return false;  // closed, or 1 s without data
    buffer_.append(chunk, static_cast<std::size_t>(n));
    return true;
  }
  bool read_line(std::string& line) {
    while (true) {
      const auto end = buffer_.find("\r\n", at_);
      if (end != std::string::npos) {
        line = buffer_.substr(at_, end - at_);
        at_ = end + 2;
        return true;
      }
      if (buffer_.size() - at_ > 8192) throw CameraError(uri_ + ": header line too long");
      compact();
      if (!fill()) return false;
    }
  }
  bool read_exact(std::uint8_t* out, std::size_t size) {
    while (buffer_.size() - at_ < size) {
      compact();
      if (!fill()) return false;
    }
    std::memcpy(out, buffer_.data() + at_, size);
    at_ += size;
    return true;
  }
  void compact() {
    buffer_.erase(0, at_);
    at_ = 0;
  }

  std::string uri_;
  int fd_;
  std::string buffer_;
  std::size_t at_ = 0;
  std::vector<std::uint8_t> jpeg_;  // the part read last
};

}  // namespace

std::unique_ptr<FrameSource> open_mjpeg_http(const hal::Uri& uri) {
  const std::string& url = uri.rest;  // http://HOST[:PORT]/PATH
  if (url.rfind("http://", 0) != 0) throw CameraError(uri.problem("mjpeg: needs an http:// URL"));
  const std::string rest = url.substr(7);
  const auto slash = rest.find('/');
  const std::string host_port = rest.substr(0, slash);
  const std::string path = slash == std::string::npos ? "/" : rest.substr(slash);
  const hal::Authority authority = hal::split_authority(host_port);
  const std::string& host = authority.host;
  const std::string port = authority.port.value_or("80");
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  if (::getaddrinfo(host.c_str(), port.c_str(), &hints, &found) != 0 || !found)
    throw CameraError(uri.problem("cannot resolve " + host_port));
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  timeval timeout{1, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &timeout, sizeof timeout);
  const int connected = ::connect(fd, found->ai_addr, found->ai_addrlen);
  ::freeaddrinfo(found);
  if (connected != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    throw CameraError(uri.problem("connect: " + why));
  }
  const std::string request = "GET " + path + " HTTP/1.0\r\nHost: " + host_port + "\r\n\r\n";
  if (::send(fd, request.data(), request.size(), MSG_NOSIGNAL) !=
      static_cast<ssize_t>(request.size())) {
    ::close(fd);
    throw CameraError(uri.problem("cannot send the request"));
  }
  auto source = std::make_unique<MjpegHttpSource>(uri.text, fd);
  if (!source->read_response_header()) throw CameraError(uri.problem("no HTTP response"));
  return source;
}

}  // namespace zeus::camera
