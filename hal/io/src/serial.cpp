#include "zeus/io/serial.hpp"

#include <cerrno>
#include <cstring>
#include <string>

#include "zeus/io/byte_stream.hpp"

namespace zeus::io {

speed_t baud_to_speed(std::int64_t baud, std::string_view where) {
  switch (baud) {
    case 4800:
      return B4800;
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 921600:
      return B921600;
    case 1000000:
      return B1000000;
    case 2000000:
      return B2000000;
    case 4000000:
      return B4000000;
    default:
      throw IoError(std::string(where) + ": option baud=" + std::to_string(baud) +
                    " is not a supported rate (4800..4000000)");
  }
}

void configure_raw(int fd, speed_t speed, std::string_view uri) {
  termios tio{};
  if (tcgetattr(fd, &tio) != 0) {
    throw IoError("'" + std::string(uri) + "': tcgetattr: " + std::strerror(errno));
  }
  cfmakeraw(&tio);
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS | CSIZE);
  tio.c_cflag |= CS8 | CLOCAL | CREAD;
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (cfsetispeed(&tio, speed) != 0 || cfsetospeed(&tio, speed) != 0 ||
      tcsetattr(fd, TCSANOW, &tio) != 0) {
    throw IoError("'" + std::string(uri) + "': tcsetattr: " + std::strerror(errno));
  }
}

}  // namespace zeus::io
