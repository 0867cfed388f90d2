# Byte-stream transports (serial, tcp, udp, file, pty) chosen by URI, and a datagram UDP
# socket with kernel timestamps. Linux only (termios, epoll, timerfd).
zeus_library(NAME zeus_hal_io
  SOURCES src/uri.cpp src/fd.cpp src/serial.cpp src/open_stream.cpp src/reconnecting_stream.cpp
          src/local_streams.cpp src/net_streams.cpp src/udp_socket.cpp
  PUBLIC_LIBS zeus_hal_uri zeus_hal_common)
