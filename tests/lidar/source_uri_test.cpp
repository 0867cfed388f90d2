// LIDAR source URIs: every documented form parses, bad ones are a SourceError naming the part.
#include <gtest/gtest.h>

#include <string>

#include "zeus/lidar/packet_source.hpp"
#include "zeus/testing/error_of.hpp"
#include "zeus/testing/uri_forms.hpp"

namespace zeus::lidar {
namespace {

std::string error_of(const std::string& uri) {
  return testing::error_of<SourceError>([&] { (void)open_packet_source(uri); });
}

// Every form packet_source.hpp, docs/lidar.md and zeusd.yaml show.
TEST(LidarSourceUri, EveryDocumentedFormParses) {
  zeus::testing::expect_uri_forms(
      {
          {"udp::2368", "udp", ":2368", 0},
          {"udp:", "udp", "", 0},
          {"udp:127.0.0.1:2368?position=8308", "udp", "127.0.0.1:2368", 1},
          {"udp:HOST:PORT?position=PORT&rcvbuf=BYTES", "udp", "HOST:PORT", 2},
          {"pcap:run.pcap?rate=realtime", "pcap", "run.pcap", 1},
          {"pcap:/d/x.pcap?rate=2.5&data_port=2368&position_port=8308&loop=1", "pcap", "/d/x.pcap",
           4},
      },
      [](const char* text) { return parse_source_uri(text); });
}

TEST(LidarSourceUri, BadOnesNameTheUriAndThePart) {
  EXPECT_EQ(error_of("tcp:x"),
            "LIDAR source URI 'tcp:x': unknown scheme 'tcp'; expected udp:HOST:PORT or pcap:FILE");
  EXPECT_EQ(error_of("pcap:"), "LIDAR source URI 'pcap:': missing file path");
  EXPECT_NE(error_of("pcap:x.pcap?rate=warp").find("option rate=warp is not realtime"),
            std::string::npos);
  EXPECT_NE(error_of("pcap:x.pcap?data_port=0").find("option data_port=0 is not a port"),
            std::string::npos);
  EXPECT_EQ(error_of("udp::0?rcvbuf=big"),
            "LIDAR source URI 'udp::0?rcvbuf=big': option rcvbuf=big is not an integer");
  EXPECT_EQ(error_of("udp::99999"), "LIDAR source URI 'udp::99999': port '99999' is not 0..65535");
}

}  // namespace
}  // namespace zeus::lidar
