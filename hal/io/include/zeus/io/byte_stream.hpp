// Byte-stream transports picked by a URI, all non-blocking with one pollable fd:
//   serial:/dev/ttyUSB0?baud=115200      termios raw 8N1 at the given baud
//   tcp:HOST:PORT[?backoff_ms=200&max_backoff_ms=5000]   client, reconnects with backoff
//   tcp-listen:HOST:PORT                 server: reads from and writes to every client
//   udp::PORT | udp:HOST:PORT            datagrams received on the bound address, as bytes
//   file:PATH[?rate=fast|realtime&baud=115200&loop=1]   replay (realtime paces at baud/10 B/s)
//   pty:[LINK]                           new pseudo-terminal; the peer opens endpoint() (or LINK)
// Every error message names the URI it came from.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "zeus/hal/config_error.hpp"

namespace zeus::io {

class IoError : public hal::ConfigError {
 public:
  using hal::ConfigError::ConfigError;
};

enum class ReadStatus : std::uint8_t {
  kData,          // bytes > 0
  kWouldBlock,    // nothing now; wait on fd()
  kEndOfStream,   // file finished (not looping) or serial/pty peer gone for good
  kDisconnected,  // connection lost; a reconnecting transport keeps trying (poll fd())
};

struct ReadResult {
  std::size_t bytes = 0;
  ReadStatus status = ReadStatus::kWouldBlock;
};

class ByteStream {
 public:
  virtual ~ByteStream() = default;
  ByteStream(const ByteStream&) = delete;
  ByteStream& operator=(const ByteStream&) = delete;

  // Stable for the stream's life (reconnects happen behind it): poll/epoll it for EPOLLIN,
  // then call read() until kWouldBlock.
  virtual int fd() const = 0;
  // Never blocks. Throws IoError only on unrecoverable errors (e.g. the device vanished).
  virtual ReadResult read(std::span<std::uint8_t> out) = 0;
  // Best effort, never blocks: returns bytes accepted (may be fewer; 0 when not connected).
  virtual std::size_t write(std::span<const std::uint8_t> data) = 0;
  // Where a peer reaches this stream: pty slave path, bound "host:port", file path...
  virtual std::string endpoint() const = 0;
  // True while bytes can flow (tcp connected, tcp-listen has a client, others: open).
  virtual bool connected() const { return true; }

  const std::string& uri() const { return uri_; }
  // Waits up to timeout_ms for fd() to become readable; true if it did.
  bool wait_readable(int timeout_ms) const;

 protected:
  explicit ByteStream(std::string uri) : uri_(std::move(uri)) {}

 private:
  std::string uri_;
};

// Opens the transport a URI names. Throws IoError naming the URI on bad syntax or failure.
std::unique_ptr<ByteStream> open_stream(std::string_view uri);

}  // namespace zeus::io
