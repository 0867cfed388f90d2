#include "zeus/hal/uri.hpp"

#include <gtest/gtest.h>

#include <string>

#include "zeus/testing/error_of.hpp"

namespace zeus::hal {
namespace {

constexpr UriScheme kSchemes[] = {
    {"tcp", "tcp:HOST:PORT"},
    {"serial", "serial:PATH?baud=N"},
    {"gst", "gst:PIPELINE", false},
};
constexpr UriGrammar kGrammar{"test", kSchemes};

std::string error_of(std::string_view text) {
  return testing::error_of<UriError>([&] { (void)parse_uri(text, kGrammar); });
}

TEST(Uri, SplitsSchemeRestAndOptions) {
  const Uri u = parse_uri("serial:/dev/ttyUSB0?baud=115200&x=y", kGrammar);
  EXPECT_EQ(u.kind, "test");
  EXPECT_EQ(u.text, "serial:/dev/ttyUSB0?baud=115200&x=y");
  EXPECT_EQ(u.scheme, "serial");
  EXPECT_EQ(u.rest, "/dev/ttyUSB0");
  EXPECT_EQ(u.integer("baud"), 115200);
  EXPECT_EQ(u.string("x"), "y");
  EXPECT_FALSE(u.integer("missing").has_value());
  EXPECT_FALSE(u.number("missing").has_value());
}

TEST(Uri, TheRestKeepsItsColons) {
  EXPECT_EQ(parse_uri("tcp:127.0.0.1:3001", kGrammar).rest, "127.0.0.1:3001");
  EXPECT_EQ(parse_uri("tcp::2368", kGrammar).rest, ":2368");
  EXPECT_EQ(parse_uri("tcp:", kGrammar).rest, "");
  EXPECT_TRUE(parse_uri("tcp:h:1", kGrammar).query.empty());
}

TEST(Uri, AnOpaqueRestIsHandedOnWhole) {
  const Uri u = parse_uri("gst:souphttpsrc location=http://h/x?a=1 ! appsink", kGrammar);
  EXPECT_EQ(u.rest, "souphttpsrc location=http://h/x?a=1 ! appsink");
  EXPECT_TRUE(u.query.empty());
}

TEST(Uri, AMissingOrUnknownSchemeListsTheAcceptedForms) {
  EXPECT_EQ(error_of("vcan0"),
            "test URI 'vcan0': no scheme; expected tcp:HOST:PORT, serial:PATH?baud=N or "
            "gst:PIPELINE");
  EXPECT_EQ(error_of(":x").substr(0, 27), "test URI ':x': no scheme; e");
  EXPECT_EQ(error_of("can:vcan0"),
            "test URI 'can:vcan0': unknown scheme 'can'; expected tcp:HOST:PORT, "
            "serial:PATH?baud=N or gst:PIPELINE");
  EXPECT_NE(error_of("TCP:h:1").find("unknown scheme 'TCP'"), std::string::npos);
}

TEST(Uri, EveryOptionIsKeyEqualsValueAndGivenOnce) {
  EXPECT_EQ(error_of("tcp:h:1?fast"), "test URI 'tcp:h:1?fast': option 'fast' is not key=value");
  EXPECT_EQ(error_of("tcp:h:1?=3"), "test URI 'tcp:h:1?=3': option '=3' is not key=value");
  EXPECT_NE(error_of("tcp:h:1?").find("option '' is not key=value"), std::string::npos);
  EXPECT_NE(error_of("tcp:h:1?a=1&&b=2").find("option '' is not key=value"), std::string::npos);
  EXPECT_NE(error_of("tcp:h:1?a=1&").find("option '' is not key=value"), std::string::npos);
  EXPECT_EQ(error_of("tcp:h:1?a=1&a=2"), "test URI 'tcp:h:1?a=1&a=2': option 'a' is given twice");
  EXPECT_EQ(parse_uri("tcp:h:1?a=", kGrammar).string("a"), "");  // an empty value is a value
  EXPECT_EQ(parse_uri("tcp:h:1?a=b=c", kGrammar).string("a"), "b=c");
}

TEST(Uri, OptionsOfTheWrongTypeNameKeyAndValue) {
  const Uri u = parse_uri("tcp:h:1?n=12x&e=&f=2.5&g=1e3", kGrammar);
  try {
    (void)u.integer("n");
    FAIL() << "12x read as an integer";
  } catch (const UriError& e) {
    EXPECT_STREQ(e.what(),
                 "test URI 'tcp:h:1?n=12x&e=&f=2.5&g=1e3': option n=12x is not an integer");
  }
  EXPECT_THROW((void)u.integer("e"), UriError);
  EXPECT_THROW((void)u.integer("f"), UriError);
  EXPECT_EQ(u.number("f"), 2.5);
  EXPECT_EQ(u.number("g"), 1000.0);
  EXPECT_THROW((void)u.number("n"), UriError);
  EXPECT_THROW((void)u.number("e"), UriError);
  EXPECT_EQ(parse_uri("tcp:h:1?n=-7", kGrammar).integer("n"), -7);
}

TEST(Uri, AConsumersOwnProblemHasTheSameShape) {
  const Uri u = parse_uri("tcp:h:99999", kGrammar);
  EXPECT_EQ(u.name(), "test URI 'tcp:h:99999'");
  EXPECT_EQ(u.problem("port '99999' is not 0..65535"),
            "test URI 'tcp:h:99999': port '99999' is not 0..65535");
  EXPECT_THROW(u.fail("x"), UriError);
}

TEST(Uri, AnAuthorityIsSplitAtTheLastColon) {
  const Authority full = split_authority("127.0.0.1:5017");
  EXPECT_EQ(full.host, "127.0.0.1");
  EXPECT_EQ(full.port, "5017");
  const Authority any = split_authority(":2368");
  EXPECT_EQ(any.host, "");
  EXPECT_EQ(any.port, "2368");
  const Authority bare = split_authority("camera.local");
  EXPECT_EQ(bare.host, "camera.local");
  EXPECT_FALSE(bare.port.has_value());
  EXPECT_EQ(split_authority("a:b:80").host, "a:b");
  EXPECT_EQ(split_authority("h:").port, "");
}

TEST(Uri, APortIsADecimalNumberUpTo65535) {
  EXPECT_EQ(parse_port("0"), 0);
  EXPECT_EQ(parse_port("65535"), 65535);
  EXPECT_FALSE(parse_port("65536").has_value());
  EXPECT_FALSE(parse_port("").has_value());
  EXPECT_FALSE(parse_port("80x").has_value());
  EXPECT_FALSE(parse_port("-1").has_value());
  EXPECT_FALSE(parse_port("http").has_value());
}

}  // namespace
}  // namespace zeus::hal
