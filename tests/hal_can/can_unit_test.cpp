// Pure parts of the CAN HAL: filters, frame validation, error-frame decoding, wire formats, URIs.
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>

#include "socketcan_codec.hpp"
#include "vbus_wire.hpp"
#include "zeus/can/can_bus.hpp"
#include "zeus/can/error_frame.hpp"
#include "zeus/can/open_bus.hpp"

namespace zeus::can {
namespace {

CanFrame make(std::uint32_t id, bool extended = false, std::uint8_t len = 0) {
  CanFrame f;
  f.id = id;
  f.extended = extended;
  f.len = len;
  for (std::uint8_t i = 0; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(0xA0 + i);
  return f;
}

TEST(CanFilter, StandardMatchesOnlyElevenBitFramesUnderMask) {
  const auto filter = CanFilter::standard(0x120, 0x7F0);
  EXPECT_TRUE(filter.matches(make(0x120)));
  EXPECT_TRUE(filter.matches(make(0x12F)));
  EXPECT_FALSE(filter.matches(make(0x130)));
  EXPECT_FALSE(filter.matches(make(0x120, true)));  // same low bits, but 29-bit
}

TEST(CanFilter, ExtendedMatchesOnlyTwentyNineBitFrames) {
  const auto filter = CanFilter::extended(0x18DAF110);
  EXPECT_TRUE(filter.matches(make(0x18DAF110, true)));
  EXPECT_FALSE(filter.matches(make(0x18DAF111, true)));
  EXPECT_FALSE(filter.matches(make(0x110)));
}

TEST(CanFilter, InvertAndEmptyListFollowCanRawSemantics) {
  CanFilter not_0x100 = CanFilter::standard(0x100);
  not_0x100.invert = true;
  EXPECT_FALSE(not_0x100.matches(make(0x100)));
  EXPECT_TRUE(not_0x100.matches(make(0x101)));
  EXPECT_FALSE(passes({}, make(0x100)));  // zero filters: nothing passes
  const CanFilter list[] = {CanFilter::standard(0x100), CanFilter::standard(0x200)};
  EXPECT_TRUE(passes(list, make(0x200)));
  EXPECT_FALSE(passes(list, make(0x300)));
  // A remote frame carries the RTR bit in the compared word, as in the kernel.
  CanFrame remote = make(0x100);
  remote.remote = true;
  EXPECT_EQ(filter_word(remote), 0x100U | kRtrFlag);
  EXPECT_FALSE((CanFilter{0x100, 0x7FF | kRtrFlag, false}).matches(remote));
}

TEST(ValidateFrame, RejectsOutOfRangeIdsAndLengthsNamingTheValue) {
  EXPECT_EQ(validate_frame(make(0x7FF), false), "");
  EXPECT_NE(validate_frame(make(0x800), false).find("0x800"), std::string::npos);
  EXPECT_EQ(validate_frame(make(0x1FFFFFFF, true), false), "");
  EXPECT_NE(validate_frame(make(0x20000000, true), false).find("29-bit"), std::string::npos);
  CanFrame long_classic = make(0x10, false, 8);
  long_classic.len = 9;
  EXPECT_NE(validate_frame(long_classic, true).find("len 9"), std::string::npos);
}

TEST(ValidateFrame, FdNeedsAnFdBusAndAnFdLength) {
  CanFrame fd = make(0x10, false, 12);
  fd.fd = true;
  EXPECT_EQ(validate_frame(fd, true), "");
  EXPECT_NE(validate_frame(fd, false).find("classic CAN bus"), std::string::npos);
  fd.len = 13;
  EXPECT_NE(validate_frame(fd, true).find("len 13"), std::string::npos);
  CanFrame brs_classic = make(0x10);
  brs_classic.brs = true;
  EXPECT_NE(validate_frame(brs_classic, true), "");
}

TEST(ErrorFrame, ControllerBitsGiveWarningPassiveActive) {
  const auto warn = make_state_error_frame(BusState::kErrorWarning, 100, 0);
  EXPECT_EQ(next_bus_state(BusState::kErrorActive, warn), BusState::kErrorWarning);
  const auto passive = make_state_error_frame(BusState::kErrorPassive, 0, 130);
  EXPECT_EQ(next_bus_state(BusState::kErrorWarning, passive), BusState::kErrorPassive);
  EXPECT_NE(decode_error_frame(passive).description.find("rx error-passive"), std::string::npos);
  const auto active = make_state_error_frame(BusState::kErrorActive, 10, 0);
  EXPECT_EQ(next_bus_state(BusState::kErrorPassive, active), BusState::kErrorActive);
}

TEST(ErrorFrame, BusOffWinsAndOnlyRestartLeavesIt) {
  const auto off = make_state_error_frame(BusState::kBusOff, 255, 0);
  EXPECT_EQ(next_bus_state(BusState::kErrorPassive, off), BusState::kBusOff);
  CanFrame ack = make(CAN_ERR_ACK, false, 8);
  ack.error = true;
  EXPECT_EQ(next_bus_state(BusState::kBusOff, ack), BusState::kBusOff);
  EXPECT_EQ(next_bus_state(BusState::kBusOff, make_restarted_error_frame()),
            BusState::kErrorActive);
}

TEST(ErrorFrame, CountersAloneDeriveTheState) {
  CanFrame counts = make(CAN_ERR_CNT | CAN_ERR_PROT, false, 8);
  counts.error = true;
  counts.data[6] = 97;
  counts.data[7] = 3;
  const auto info = decode_error_frame(counts);
  EXPECT_FALSE(info.new_state.has_value());
  ASSERT_TRUE(info.tx_error_count.has_value());
  EXPECT_EQ(*info.tx_error_count, 97);
  EXPECT_EQ(next_bus_state(BusState::kErrorActive, counts), BusState::kErrorWarning);
  counts.data[6] = 128;
  EXPECT_EQ(next_bus_state(BusState::kErrorActive, counts), BusState::kErrorPassive);
}

TEST(ErrorFrame, ShortErrorFrameDoesNotReadPastLen) {
  CanFrame shortie = make(CAN_ERR_CRTL | CAN_ERR_CNT, false, 1);
  shortie.error = true;
  shortie.data[1] = CAN_ERR_CRTL_TX_PASSIVE;  // beyond len: must be ignored
  shortie.data[6] = 200;
  const auto info = decode_error_frame(shortie);
  EXPECT_FALSE(info.new_state.has_value());
  EXPECT_EQ(info.tx_error_count.value_or(99), 0);
}

TEST(SocketCanCodec, RoundTripsClassicFdExtendedRemoteAndError) {
  std::vector<CanFrame> frames;
  frames.push_back(make(0x123, false, 8));
  frames.push_back(make(0x1ABCDEF0, true, 3));
  CanFrame fd = make(0x7A, false, 64);
  fd.fd = true;
  fd.brs = true;
  frames.push_back(fd);
  CanFrame remote = make(0x55, false, 0);
  remote.remote = true;
  remote.len = 4;
  frames.push_back(remote);
  frames.push_back(make_state_error_frame(BusState::kBusOff, 255, 1));
  for (const auto& frame : frames) {
    canfd_frame kernel;
    const std::size_t size = detail::to_kernel(frame, kernel);
    EXPECT_EQ(size, frame.fd ? CANFD_MTU : CAN_MTU);
    const auto back = detail::from_kernel(kernel, size);
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(*back, frame) << "id " << frame.id;
  }
  canfd_frame kernel{};
  EXPECT_FALSE(detail::from_kernel(kernel, 15).has_value());
  const auto err = detail::to_kernel(make_restarted_error_frame(), kernel);
  EXPECT_EQ(err, CAN_MTU);
  EXPECT_EQ(kernel.can_id, CAN_ERR_FLAG | CAN_ERR_RESTARTED);
}

TEST(VbusWire, RoundTripsAndRejectsGarbage) {
  CanFrame fd = make(0x1FFFFFFF, true, 48);
  fd.fd = true;
  fd.esi = true;
  const auto wire = detail::to_wire(fd);
  const auto back = detail::from_wire(&wire, sizeof wire);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(*back, fd);
  EXPECT_FALSE(detail::from_wire(&wire, sizeof wire - 1).has_value());
  auto bad_magic = wire;
  bad_magic.magic = 0;
  EXPECT_FALSE(detail::from_wire(&bad_magic, sizeof bad_magic).has_value());
  auto classic_too_long = detail::to_wire(make(0x1, false, 8));
  classic_too_long.len = 9;
  EXPECT_FALSE(detail::from_wire(&classic_too_long, sizeof classic_too_long).has_value());
}

TEST(BusUri, ParsesBothSchemesAndExplainsBadOnes) {
  EXPECT_EQ(parse_bus_uri("socketcan:vcan0").target, "vcan0");
  EXPECT_EQ(parse_bus_uri("socketcan:can0").scheme, "socketcan");
  EXPECT_EQ(parse_bus_uri("vbus:bench").scheme, "vbus");
  EXPECT_EQ(parse_bus_uri("vbus:bench-rtt_2.x").target, "bench-rtt_2.x");
  const auto message = [](const char* uri) {
    try {
      (void)parse_bus_uri(uri);
    } catch (const BusError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("vcan0").find("no scheme"), std::string::npos);
  EXPECT_EQ(message("can:vcan0"),
            "bus URI 'can:vcan0': unknown scheme 'can'; expected socketcan:<interface> or "
            "vbus:<name>");
  EXPECT_NE(message("vbus:").find("empty bus name"), std::string::npos);
  EXPECT_NE(message("vbus:a/b").find("'/' at column 7"), std::string::npos);
  EXPECT_NE(message("vbus:..").find("not starting with '.'"), std::string::npos);
  EXPECT_NE(message("vbus:bench?x=1").find("'?' at column 11"), std::string::npos);
  EXPECT_NE(message("socketcan:averyveryverylongname").find("longer than 15"), std::string::npos);
}

TEST(OpenBus, MissingSocketCanInterfaceIsAClearError) {
  try {
    auto bus = open_bus("socketcan:zeusnope0");
    FAIL() << "opened a bus on an interface that does not exist";
  } catch (const BusError& e) {
    const std::string what = e.what();
    // Without kernel CAN the socket itself fails; with it, the interface lookup does.
    EXPECT_TRUE(what.find("zeusnope0") != std::string::npos) << what;
    EXPECT_TRUE(what.find("no SocketCAN") != std::string::npos ||
                what.find("no network interface") != std::string::npos)
        << what;
  }
}

}  // namespace
}  // namespace zeus::can
