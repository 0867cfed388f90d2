// termios helpers shared by the serial and pty transports.
#pragma once

#include <termios.h>

#include <cstdint>
#include <string_view>

namespace zeus::io {

// Maps a numeric baud (9600 ... 4000000) to its termios speed; throws IoError "<where>: ...",
// `where` naming the URI it came from (a Uri's name()).
speed_t baud_to_speed(std::int64_t baud, std::string_view where);
// Raw 8N1, no flow control, receiver on, modem lines ignored, non-canonical VMIN=0/VTIME=0.
void configure_raw(int fd, speed_t speed, std::string_view uri);

}  // namespace zeus::io
