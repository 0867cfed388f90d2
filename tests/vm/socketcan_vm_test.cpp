// socketcan backend on a real kernel: run inside the QEMU guest by run_in_vm.sh (vcan0 mtu 72,
// vcan1 mtu 16). Outside a guest with vcan the tests skip.
#include <gtest/gtest.h>
#include <net/if.h>
#include <sys/epoll.h>
#include <sys/socket.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>

#include "child_process.hpp"
#include "test_frames.hpp"
#include "zeus/can/error_frame.hpp"
#include "zeus/can/open_bus.hpp"
#include "zeus/hal/clock.hpp"

namespace zeus::can {
namespace {

using namespace std::chrono_literals;
using hal::realtime_ns;
using test::ChildProcess;
using test::frame;

class SocketCan : public ::testing::Test {
 protected:
  void SetUp() override {
    if (::if_nametoindex("vcan0") == 0 || ::if_nametoindex("vcan1") == 0) {
      GTEST_SKIP() << "needs vcan0 (mtu 72) and vcan1 (mtu 16): run via tests/vm/run_in_vm.sh";
    }
  }
};

void shell(const std::string& command) {
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
}

TEST_F(SocketCan, SendReceiveWithKernelTimestampsNotOwnFrames) {
  auto a = open_bus("socketcan:vcan0");
  auto b = open_bus("socketcan:vcan0");
  EXPECT_EQ(a->name(), "vcan0");
  const auto before = realtime_ns();
  ASSERT_EQ(a->send(frame(0x123, {0xDE, 0xAD, 0xBE, 0xEF})), SendResult::kSent);
  ASSERT_EQ(a->send(frame(0x1ABCDEF0, {1, 2, 3}, true)), SendResult::kSent);
  const auto first = b->receive(1s);
  const auto second = b->receive(1s);
  const auto after = realtime_ns();
  ASSERT_TRUE(first && second);
  EXPECT_EQ(*first, frame(0x123, {0xDE, 0xAD, 0xBE, 0xEF}));
  EXPECT_EQ(*second, frame(0x1ABCDEF0, {1, 2, 3}, true));
  EXPECT_GE(first->stamp_ns, before);
  EXPECT_LE(second->stamp_ns, after);
  EXPECT_LE(first->stamp_ns, second->stamp_ns);
  EXPECT_FALSE(a->receive(20ms).has_value()) << "own frames are not looped back to the sender";
  EXPECT_EQ(a->counters().tx_frames, 2U);
  EXPECT_EQ(b->counters().rx_frames, 2U);
}

TEST_F(SocketCan, KernelFiltersStandardExtendedInvertAndEmpty) {
  auto tx = open_bus("socketcan:vcan0");
  auto rx = open_bus("socketcan:vcan0");
  const CanFilter filters[] = {CanFilter::standard(0x100, 0x700),
                               CanFilter::extended(0x18FF0000, 0x1FFF0000)};
  rx->set_filters(filters);
  ASSERT_EQ(tx->send(frame(0x200, {1})), SendResult::kSent);
  ASSERT_EQ(tx->send(frame(0x1AB, {2})), SendResult::kSent);
  ASSERT_EQ(tx->send(frame(0x100, {3}, true)), SendResult::kSent);  // 29-bit: no match
  ASSERT_EQ(tx->send(frame(0x18FF1234, {4}, true)), SendResult::kSent);
  EXPECT_EQ(rx->receive(1s).value_or(CanFrame{}).data[0], 2);
  EXPECT_EQ(rx->receive(1s).value_or(CanFrame{}).data[0], 4);
  EXPECT_FALSE(rx->receive(20ms).has_value());
  CanFilter not_0x300 = CanFilter::standard(0x300);
  not_0x300.invert = true;
  rx->set_filters({&not_0x300, 1});
  ASSERT_EQ(tx->send(frame(0x300, {5})), SendResult::kSent);
  ASSERT_EQ(tx->send(frame(0x301, {6})), SendResult::kSent);
  EXPECT_EQ(rx->receive(1s).value_or(CanFrame{}).data[0], 6);
  rx->set_filters({});
  ASSERT_EQ(tx->send(frame(0x301, {7})), SendResult::kSent);
  EXPECT_FALSE(rx->receive(20ms).has_value()) << "no filters: nothing";
  rx->accept_all();
  ASSERT_EQ(tx->send(frame(0x555, {8})), SendResult::kSent);
  EXPECT_EQ(rx->receive(1s).value_or(CanFrame{}).data[0], 8);
}

TEST_F(SocketCan, FdOnAnFdInterfaceAndRejectedOnAClassicOne) {
  auto tx = open_bus("socketcan:vcan0");
  auto rx = open_bus("socketcan:vcan0");
  EXPECT_TRUE(tx->fd_capable());
  CanFrame fd;
  fd.id = 0x7A0;
  fd.fd = true;
  fd.brs = true;
  fd.len = 64;
  for (std::uint8_t i = 0; i < 64; ++i) fd.data[i] = static_cast<std::uint8_t>(255 - i);
  ASSERT_EQ(tx->send(fd), SendResult::kSent);
  ASSERT_EQ(tx->send(frame(0x7A1, {9})), SendResult::kSent);  // classic still works
  const auto got = rx->receive(1s);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(*got, fd);
  EXPECT_FALSE(rx->receive(1s).value_or(CanFrame{}).fd);
  auto classic = open_bus("socketcan:vcan1");
  EXPECT_FALSE(classic->fd_capable());
  EXPECT_EQ(classic->send(fd), SendResult::kInvalid);
  EXPECT_NE(classic->last_error().find("classic CAN bus"), std::string::npos)
      << classic->last_error();
}

TEST_F(SocketCan, ErrorFramesDriveTheBusState) {
  auto controller = open_bus("socketcan:vcan0");  // stands in for a CAN controller driver
  BusOptions deliver;
  deliver.deliver_error_frames = true;
  auto rx = open_bus("socketcan:vcan0", deliver);
  auto quiet = open_bus("socketcan:vcan0");
  const SendResult sent = controller->send(make_state_error_frame(BusState::kErrorPassive, 130, 0));
  if (sent != SendResult::kSent)
    GTEST_SKIP() << "kernel refuses error frames from userspace: " << controller->last_error();
  const auto got = rx->receive(1s);
  ASSERT_TRUE(got.has_value());
  EXPECT_TRUE(got->error);
  EXPECT_EQ(rx->state(), BusState::kErrorPassive);
  ASSERT_EQ(controller->send(make_state_error_frame(BusState::kBusOff, 255, 0)), SendResult::kSent);
  ASSERT_EQ(controller->send(frame(0x10, {1})), SendResult::kSent);
  EXPECT_EQ(quiet->receive(1s).value_or(CanFrame{}).id, 0x10U) << "error frames are not returned";
  EXPECT_EQ(quiet->state(), BusState::kBusOff);
  EXPECT_EQ(quiet->counters().rx_error_frames, 2U);
  ASSERT_EQ(controller->send(make_restarted_error_frame()), SendResult::kSent);
  ASSERT_EQ(controller->send(frame(0x11, {2})), SendResult::kSent);
  EXPECT_EQ(quiet->receive(1s).value_or(CanFrame{}).id, 0x11U);
  EXPECT_EQ(quiet->state(), BusState::kErrorActive);
}

TEST_F(SocketCan, FullTxQueueIsQueuedCountedAndNeverBlocks) {
  // A token-bucket qdisc that drains ~100 frames/s and holds almost nothing: the kernel answers
  // ENOBUFS as a real controller's full queue would.
  shell("tc qdisc replace dev vcan1 root tbf rate 16kbit burst 32 limit 32");
  auto tx = open_bus("socketcan:vcan1", BusOptions{8, false});
  constexpr int kBurst = 500;
  int sent = 0, queued = 0, other = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < kBurst; ++i) {
    switch (tx->send(frame(0x42, {static_cast<std::uint8_t>(i)}))) {
      case SendResult::kSent:
        ++sent;
        break;
      case SendResult::kQueued:
        ++queued;
        break;
      default:
        ++other;
        break;
    }
    EXPECT_LE(tx->tx_queue_depth(), 8U);
  }
  const auto took = std::chrono::steady_clock::now() - start;
  const auto c = tx->counters();
  shell("tc qdisc del dev vcan1 root");
  EXPECT_LT(took, 2s) << "send must never block";
  EXPECT_EQ(other, 0) << tx->last_error();
  EXPECT_GT(queued, 0);
  EXPECT_GT(c.tx_enobufs, 0U);
  EXPECT_EQ(c.tx_queued, static_cast<std::uint64_t>(queued));
  EXPECT_EQ(c.tx_frames + c.tx_dropped + tx->tx_queue_depth(), static_cast<std::uint64_t>(kBurst));
  EXPECT_GT(c.tx_dropped, 0U) << "8 slots cannot hold the burst: the oldest are dropped";
  // With the qdisc gone the rest drains.
  EXPECT_EQ(tx->flush_tx(), 0U);
  EXPECT_GT(tx->counters().tx_retried, 0U);
}

TEST_F(SocketCan, InterfaceDownIsAnErrorNamingTheCause) {
  auto tx = open_bus("socketcan:vcan1");
  shell("ip link set vcan1 down");
  const SendResult result = tx->send(frame(0x1, {1}));
  const std::string why = tx->last_error();
  shell("ip link set vcan1 up");
  EXPECT_EQ(result, SendResult::kError);
  EXPECT_NE(why.find("interface down"), std::string::npos) << why;
  EXPECT_EQ(tx->counters().tx_errors, 1U);
  EXPECT_EQ(tx->send(frame(0x1, {1})), SendResult::kSent);
}

TEST_F(SocketCan, KernelReceiveOverflowIsCounted) {
  auto tx = open_bus("socketcan:vcan0");
  auto rx = open_bus("socketcan:vcan0");
  const int small = 4096;  // a dozen frames
  ASSERT_EQ(::setsockopt(rx->fd(), SOL_SOCKET, SO_RCVBUF, &small, sizeof small), 0);
  // Paced so the sender's own buffer never fills: every loss happens at the receiving socket.
  for (int i = 0; i < 500; ++i) {
    ASSERT_EQ(tx->send(frame(0x77, {1})), SendResult::kSent) << tx->last_error();
    if (i % 20 == 19) std::this_thread::sleep_for(1ms);
  }
  std::uint64_t got = 0;
  while (rx->receive(50ms)) ++got;
  // The kernel reports the drop count with the next frame it delivers.
  ASSERT_EQ(tx->send(frame(0x78, {2})), SendResult::kSent);
  ASSERT_EQ(rx->receive(1s).value_or(CanFrame{}).id, 0x78U);
  EXPECT_GT(rx->counters().rx_dropped, 0U);
  EXPECT_EQ(got + rx->counters().rx_dropped, 500U);
}

TEST_F(SocketCan, MissingInterfaceAndNonCanInterfaceAreClearErrors) {
  try {
    (void)open_bus("socketcan:vcan9");
    ADD_FAILURE() << "vcan9 does not exist";
  } catch (const BusError& e) {
    EXPECT_NE(std::string(e.what()).find("no network interface 'vcan9'"), std::string::npos)
        << e.what();
  }
  try {
    (void)open_bus("socketcan:lo");
    ADD_FAILURE() << "lo is not CAN";
  } catch (const BusError& e) {
    EXPECT_NE(std::string(e.what()).find("not a CAN interface"), std::string::npos) << e.what();
  }
}

TEST_F(SocketCan, FdIsPollableWithEpoll) {
  auto tx = open_bus("socketcan:vcan0");
  auto rx = open_bus("socketcan:vcan0");
  const int ep = ::epoll_create1(EPOLL_CLOEXEC);
  epoll_event ev{};
  ev.events = EPOLLIN;
  ASSERT_EQ(::epoll_ctl(ep, EPOLL_CTL_ADD, rx->fd(), &ev), 0);
  epoll_event out{};
  EXPECT_EQ(::epoll_wait(ep, &out, 1, 0), 0);
  ASSERT_EQ(tx->send(frame(0x55, {5})), SendResult::kSent);
  EXPECT_EQ(::epoll_wait(ep, &out, 1, 1000), 1);
  ::close(ep);
  EXPECT_EQ(rx->receive(0ns).value_or(CanFrame{}).id, 0x55U);
}

// Interop with can-utils: the kernel side is the reference.
TEST_F(SocketCan, CandumpSeesOurFramesAndWeSeeCansend) {
  ChildProcess candump({"/usr/bin/candump", "-L", "vcan0"});
  ASSERT_TRUE(candump.started());
  auto bus = open_bus("socketcan:vcan0");
  // Probe until candump is listening (a loaded guest can take seconds to start it).
  bool listening = false;
  for (int i = 0; i < 100 && !listening; ++i) {
    ASSERT_EQ(bus->send(frame(0x7E0, {0})), SendResult::kSent);
    listening = candump.read_until("7E0#00", 200ms).find("7E0#00") != std::string::npos;
  }
  ASSERT_TRUE(listening) << "candump never started";
  CanFrame fd;
  fd.id = 0x123;
  fd.fd = true;
  fd.brs = true;
  fd.len = 12;
  for (std::uint8_t i = 0; i < 12; ++i) fd.data[i] = static_cast<std::uint8_t>(0x10 + i);
  ASSERT_EQ(bus->send(frame(0x1F0, {0x80, 0x4A, 0x0F, 0x00})), SendResult::kSent);
  ASSERT_EQ(bus->send(frame(0x18DAF110, {0x02, 0x10, 0x03}, true)), SendResult::kSent);
  ASSERT_EQ(bus->send(fd), SendResult::kSent);
  const std::string out = candump.read_until("123##", 10s);
  EXPECT_NE(out.find(" vcan0 1F0#804A0F00"), std::string::npos) << out;
  EXPECT_NE(out.find(" vcan0 18DAF110#021003"), std::string::npos) << out;
  // Flag nibble 5 = FDF|BRS: the kernel marks FD frames with CANFD_FDF, newer candump prints it.
  EXPECT_NE(out.find(" vcan0 123##5101112131415161718191A1B"), std::string::npos) << out;
  while (bus->receive(0ns)) {
  }

  ASSERT_EQ(std::system("cansend vcan0 1F334455#1122334455667788"), 0);
  ASSERT_EQ(std::system("cansend vcan0 7FF##3AABBCCDDEEFF0011"), 0);
  ASSERT_EQ(std::system("cansend vcan0 321#R"), 0);
  auto got = bus->receive(1s);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(*got, frame(0x1F334455, {0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88}, true));
  got = bus->receive(1s);
  ASSERT_TRUE(got.has_value());
  EXPECT_TRUE(got->fd && got->brs && got->esi);
  EXPECT_EQ(got->len, 8);
  EXPECT_EQ(got->data[0], 0xAA);
  got = bus->receive(1s);
  ASSERT_TRUE(got.has_value());
  EXPECT_TRUE(got->remote);
  EXPECT_EQ(got->id, 0x321U);
}

}  // namespace
}  // namespace zeus::can
