// hal/io transports on real kernel objects: loopback TCP/UDP sockets, a pty pair, files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "zeus/io/byte_stream.hpp"
#include "zeus/io/udp_socket.hpp"
#include "zeus/io/uri.hpp"
#include "zeus/testing/uri_forms.hpp"

namespace zeus::io {
namespace {

using Clock = std::chrono::steady_clock;

std::span<const std::uint8_t> bytes_of(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

// Reads until `want` bytes arrived or the deadline passed.
std::string read_some(ByteStream& s, std::size_t want, int timeout_ms = 2000) {
  std::string got;
  std::uint8_t buf[4096];
  const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
  while (got.size() < want && Clock::now() < deadline) {
    s.wait_readable(20);
    const auto r = s.read(buf);
    if (r.status == ReadStatus::kData) got.append(reinterpret_cast<char*>(buf), r.bytes);
    if (r.status == ReadStatus::kEndOfStream) break;
  }
  return got;
}

std::filesystem::path temp_path(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("zeus_io_" + std::to_string(::getpid()) + "_" + name);
}

TEST(TransportUri, ParsesSchemeAddressAndOptions) {
  const auto u = parse_transport_uri("serial:/dev/ttyUSB0?baud=115200&x=y");
  EXPECT_EQ(u.scheme, "serial");
  EXPECT_EQ(u.rest, "/dev/ttyUSB0");
  EXPECT_EQ(u.integer("baud"), 115200);
  EXPECT_EQ(u.string("x"), "y");
  EXPECT_FALSE(u.integer("missing").has_value());
}

// Every form byte_stream.hpp and docs/gnss.md show.
TEST(TransportUri, EveryDocumentedFormParses) {
  zeus::testing::expect_uri_forms(
      {
          {"serial:/dev/ttyUSB0?baud=115200", "serial", "/dev/ttyUSB0", 1},
          {"serial:/tmp/gnss0", "serial", "/tmp/gnss0", 0},
          {"tcp:127.0.0.1:5017", "tcp", "127.0.0.1:5017", 0},
          {"tcp:HOST:PORT?backoff_ms=100&max_backoff_ms=5000", "tcp", "HOST:PORT", 2},
          {"tcp-listen:127.0.0.1:5017", "tcp-listen", "127.0.0.1:5017", 0},
          {"udp::2368", "udp", ":2368", 0},
          {"udp:127.0.0.1:2368", "udp", "127.0.0.1:2368", 0},
          {"file:drive.csv", "file", "drive.csv", 0},
          {"file:/x/capture.log?rate=realtime&baud=115200&loop=0", "file", "/x/capture.log", 3},
          {"pty:", "pty", "", 0},
          {"pty:/tmp/gnss0", "pty", "/tmp/gnss0", 0},
      },
      [](const char* text) { return parse_transport_uri(text); });
  EXPECT_EQ(parse_host_port(":2368", "x").port, 2368);
  EXPECT_EQ(parse_host_port("127.0.0.1:5017", "x").host, "127.0.0.1");
}

TEST(Uri, ErrorsNameTheUri) {
  auto message_of = [](const char* uri) {
    try {
      open_stream(uri);
    } catch (const IoError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message_of("nonsense").find("transport URI 'nonsense': no scheme"), std::string::npos);
  EXPECT_NE(message_of("carrier-pigeon:x").find("unknown scheme 'carrier-pigeon'"),
            std::string::npos);
  EXPECT_NE(message_of("tcp:127.0.0.1:5000?fast").find("option 'fast' is not key=value"),
            std::string::npos);
  EXPECT_NE(message_of("serial:/dev/does-not-exist?baud=115200").find("/dev/does-not-exist"),
            std::string::npos);
  EXPECT_NE(message_of("serial:/dev/null?baud=12345").find("baud=12345"), std::string::npos);
  EXPECT_NE(message_of("tcp:127.0.0.1:99999").find("port '99999'"), std::string::npos);
  EXPECT_NE(message_of("file:/tmp/x?rate=warp").find("rate=warp"), std::string::npos);
  EXPECT_NE(message_of("tcp:127.0.0.1:5000?backoff_ms=abc").find("backoff_ms=abc"),
            std::string::npos);
}

TEST(TcpTransport, ClientAndServerExchangeBytesOnLoopback) {
  auto server = open_stream("tcp-listen:127.0.0.1:0");
  const std::string endpoint = server->endpoint();
  auto client = open_stream("tcp:" + endpoint);
  const auto deadline = Clock::now() + std::chrono::seconds(2);
  while ((!client->connected() || !server->connected()) && Clock::now() < deadline) {
    std::uint8_t b[16];
    client->wait_readable(10);
    client->read(b);
    server->read(b);
  }
  ASSERT_TRUE(client->connected());
  ASSERT_TRUE(server->connected());
  EXPECT_EQ(server->write(bytes_of("$GPHDT,1.0,T*00\r\n")), 17U);
  EXPECT_EQ(read_some(*client, 17), "$GPHDT,1.0,T*00\r\n");
  EXPECT_EQ(client->write(bytes_of("log bestposb\r\n")), 14U);
  EXPECT_EQ(read_some(*server, 14), "log bestposb\r\n");
}

TEST(TcpTransport, ClientReconnectsAfterTheServerRestarts) {
  auto first = open_stream("tcp-listen:127.0.0.1:0");
  const std::string endpoint = first->endpoint();
  auto client = open_stream("tcp:" + endpoint + "?backoff_ms=20&max_backoff_ms=50");
  first->write(bytes_of("x"));
  std::string got = read_some(*client, 1);
  for (int i = 0; i < 50 && got.empty(); ++i) {
    first->write(bytes_of("x"));
    got = read_some(*client, 1, 20);
  }
  ASSERT_EQ(got.substr(0, 1), "x");
  first.reset();  // server gone: client sees the close and starts backing off
  std::uint8_t b[16];
  for (int i = 0; i < 20; ++i) {
    client->wait_readable(10);
    client->read(b);
  }
  EXPECT_FALSE(client->connected());
  auto second = open_stream("tcp-listen:" + endpoint);
  const auto deadline = Clock::now() + std::chrono::seconds(3);
  std::string after;
  while (after.empty() && Clock::now() < deadline) {
    second->write(bytes_of("y"));
    after = read_some(*client, 1, 20);
  }
  EXPECT_EQ(after.substr(0, 1), "y");
  EXPECT_TRUE(client->connected());
}

TEST(UdpSocket, DatagramsCarryKernelTimestampsAndSender) {
  UdpOptions options;
  options.receive_buffer_bytes = 1 << 20;
  auto rx = UdpSocket::bind("127.0.0.1:0", options);
  auto tx = UdpSocket::bind("127.0.0.1:0");
  const auto before = std::chrono::system_clock::now().time_since_epoch();
  ASSERT_TRUE(tx.send_to(bytes_of("velodyne-packet"), rx.local()));
  ASSERT_TRUE(rx.wait_readable(1000));
  std::uint8_t buf[2048];
  Datagram d;
  ASSERT_TRUE(rx.receive(buf, d));
  EXPECT_EQ(std::string(reinterpret_cast<char*>(buf), d.size), "velodyne-packet");
  EXPECT_FALSE(d.truncated);
  EXPECT_EQ(d.from.port(), tx.local().port());
  const auto before_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(before).count();
  EXPECT_GE(d.stamp_ns, before_ns - 1'000'000);
  EXPECT_LT(d.stamp_ns, before_ns + 1'000'000'000);
  EXPECT_FALSE(rx.receive(buf, d));  // nothing more queued: returns at once
}

TEST(UdpSocket, ReceiveManyBatchesAndFlagsTruncation) {
  auto rx = UdpSocket::bind("127.0.0.1:0");
  auto tx = UdpSocket::bind("127.0.0.1:0");
  for (int i = 0; i < 5; ++i)
    ASSERT_TRUE(tx.send_to(bytes_of("packet-" + std::to_string(i)), rx.local()));
  ASSERT_TRUE(tx.send_to(bytes_of(std::string(100, 'z')), rx.local()));
  ASSERT_TRUE(rx.wait_readable(1000));
  std::uint8_t storage[8][16];
  std::span<std::uint8_t> buffers[8];
  for (int i = 0; i < 8; ++i) buffers[i] = storage[i];
  Datagram out[8];
  std::size_t total = 0;
  const auto deadline = Clock::now() + std::chrono::seconds(1);
  while (total < 6 && Clock::now() < deadline) {
    const auto n =
        rx.receive_many(std::span(buffers).subspan(total), std::span(out).subspan(total));
    total += n;
  }
  ASSERT_EQ(total, 6U);
  EXPECT_EQ(std::string(reinterpret_cast<char*>(storage[3]), out[3].size), "packet-3");
  EXPECT_TRUE(out[5].truncated);
  EXPECT_EQ(out[5].size, 16U);
}

TEST(UdpTransport, DatagramsReadAsAByteStream) {
  auto stream = open_stream("udp:127.0.0.1:0");
  auto tx = UdpSocket::bind("127.0.0.1:0");
  ASSERT_TRUE(tx.send_to(bytes_of("$GPHDT,"), UdpEndpoint::parse(stream->endpoint())));
  ASSERT_TRUE(tx.send_to(bytes_of("1.0,T*00\r\n"), UdpEndpoint::parse(stream->endpoint())));
  EXPECT_EQ(read_some(*stream, 17), "$GPHDT,1.0,T*00\r\n");
}

TEST(FileTransport, FastReplayReadsEverythingThenEnds) {
  const auto path = temp_path("fast.nmea");
  std::ofstream(path) << std::string(10000, 'a');
  auto f = open_stream("file:" + path.string());
  EXPECT_EQ(read_some(*f, 20000).size(), 10000U);
  std::uint8_t b[8];
  EXPECT_EQ(f->read(b).status, ReadStatus::kEndOfStream);
  std::filesystem::remove(path);
}

TEST(FileTransport, RealtimeReplayIsPacedAtTheBaudRate) {
  const auto path = temp_path("paced.nmea");
  std::ofstream(path) << std::string(960, 'b');  // 960 B at 9600 baud (960 B/s) = 1.0 s
  auto f = open_stream("file:" + path.string() + "?rate=realtime&baud=9600");
  const auto start = Clock::now();
  const auto got = read_some(*f, 960, 3000);
  const double elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
  EXPECT_EQ(got.size(), 960U);
  EXPECT_GT(elapsed_s, 0.9);
  EXPECT_LT(elapsed_s, 1.5);
  std::filesystem::remove(path);
}

TEST(PtyTransport, SerialOpensTheSlaveAndBytesFlowBothWays) {
  const auto link = temp_path("gnss_pty");
  auto pty = open_stream("pty:" + link.string());
  EXPECT_EQ(pty->endpoint(), link.string());
  ASSERT_TRUE(std::filesystem::is_symlink(link));
  auto serial = open_stream("serial:" + link.string() + "?baud=115200");
  // Bytes a raw line would mangle (CR, ^C, ^S, 0xFF, NUL) must pass unchanged.
  const std::string binary("\xaa\x44\x12\r\n\x03\x13\xff$\0", 10);
  EXPECT_EQ(pty->write(bytes_of(binary)), binary.size());
  EXPECT_EQ(read_some(*serial, binary.size()), binary);
  EXPECT_EQ(serial->write(bytes_of("unlogall\r\n")), 10U);
  EXPECT_EQ(read_some(*pty, 10), "unlogall\r\n");
  pty.reset();
  EXPECT_FALSE(std::filesystem::exists(link));
}

}  // namespace
}  // namespace zeus::io
