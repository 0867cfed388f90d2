// vbus behaves like vcan between real nodes: in-process nodes and separate processes.
#include <sys/epoll.h>
#include <sys/socket.h>
#include <sys/un.h>

#include <atomic>
#include <cstring>
#include <thread>

#include "child_process.hpp"
#include "vbus_fixture.hpp"
#include "zeus/can/error_frame.hpp"
#include "zeus/can/open_bus.hpp"
#include "zeus/hal/clock.hpp"

namespace zeus::can {
namespace {

using namespace std::chrono_literals;
using test::ChildProcess;
using VbusNodes = test::VbusTest;

const std::string kNode = std::string(ZEUS_BINARY_DIR) + "/tests/vbus_test_node";

CanFrame frame_with(std::uint32_t id, std::uint32_t seq, std::uint8_t len = 4) {
  CanFrame f;
  f.id = id;
  f.len = len;
  for (int b = 0; b < 4 && b < len; ++b) f.data[b] = static_cast<std::uint8_t>(seq >> (8 * b));
  return f;
}
std::uint32_t seq_of(const CanFrame& f) {
  return static_cast<std::uint32_t>(f.data[0] | (f.data[1] << 8) | (f.data[2] << 16) |
                                    (f.data[3] << 24));
}

TEST_F(VbusNodes, EveryNodeSeesTheOthersButNotItself) {
  auto a = open_bus("vbus:t");
  auto b = open_bus("vbus:t");
  auto c = open_bus("vbus:t");
  ASSERT_EQ(a->send(frame_with(0x10, 1)), SendResult::kSent);
  for (auto* rx : {b.get(), c.get()}) {
    const auto got = rx->receive(1s);
    ASSERT_TRUE(got.has_value());
    EXPECT_EQ(got->id, 0x10U);
    EXPECT_EQ(seq_of(*got), 1U);
  }
  EXPECT_FALSE(a->receive(20ms).has_value()) << "a node must not hear its own frame";
  ASSERT_EQ(c->send(frame_with(0x20, 2)), SendResult::kSent);
  EXPECT_EQ(a->receive(1s).value_or(CanFrame{}).id, 0x20U);
  EXPECT_EQ(b->receive(1s).value_or(CanFrame{}).id, 0x20U);
  EXPECT_EQ(a->counters().tx_frames, 1U);
  EXPECT_EQ(b->counters().rx_frames, 2U);
}

TEST_F(VbusNodes, SeparateBusNamesAreIsolated) {
  auto a = open_bus("vbus:one");
  auto b = open_bus("vbus:two");
  ASSERT_EQ(a->send(frame_with(0x10, 1)), SendResult::kSent);
  EXPECT_FALSE(b->receive(30ms).has_value());
}

TEST_F(VbusNodes, FiltersAreHonouredAndCounted) {
  auto tx = open_bus("vbus:f");
  auto rx = open_bus("vbus:f");
  const CanFilter only_0x1x0[] = {CanFilter::standard(0x100, 0x70F),
                                  CanFilter::extended(0x1234567)};
  rx->set_filters(only_0x1x0);
  CanFrame ext = frame_with(0x1234567, 9);
  ext.extended = true;
  for (const auto& f : {frame_with(0x200, 1), frame_with(0x110, 2), ext, frame_with(0x101, 3),
                        frame_with(0x170, 4)}) {
    ASSERT_EQ(tx->send(f), SendResult::kSent);
  }
  EXPECT_EQ(rx->receive(1s).value_or(CanFrame{}).id, 0x110U);
  EXPECT_EQ(rx->receive(1s).value_or(CanFrame{}).id, 0x1234567U);
  EXPECT_EQ(rx->receive(1s).value_or(CanFrame{}).id, 0x170U);
  EXPECT_FALSE(rx->receive(20ms).has_value());
  EXPECT_EQ(rx->counters().rx_filtered, 2U);
  rx->set_filters({});
  ASSERT_EQ(tx->send(frame_with(0x110, 5)), SendResult::kSent);
  EXPECT_FALSE(rx->receive(20ms).has_value()) << "an empty filter list passes nothing";
  rx->accept_all();
  ASSERT_EQ(tx->send(frame_with(0x333, 6)), SendResult::kSent);
  EXPECT_EQ(rx->receive(1s).value_or(CanFrame{}).id, 0x333U);
}

TEST_F(VbusNodes, FdFramesCarrySixtyFourBytesAndFlags) {
  auto tx = open_bus("vbus:fd");
  auto rx = open_bus("vbus:fd");
  EXPECT_TRUE(tx->fd_capable());
  CanFrame fd;
  fd.id = 0x7FF;
  fd.fd = true;
  fd.brs = true;
  fd.len = 64;
  for (std::size_t i = 0; i < 64; ++i) fd.data[i] = static_cast<std::uint8_t>(i * 3);
  ASSERT_EQ(tx->send(fd), SendResult::kSent);
  const auto got = rx->receive(1s);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(*got, fd);
  fd.len = 13;
  EXPECT_EQ(tx->send(fd), SendResult::kInvalid);
  EXPECT_NE(tx->last_error().find("len 13"), std::string::npos) << tx->last_error();
  EXPECT_EQ(tx->counters().tx_invalid, 1U);
}

TEST_F(VbusNodes, ReceiveStampsWithRealtimeAndHonoursTimeout) {
  auto tx = open_bus("vbus:ts");
  auto rx = open_bus("vbus:ts");
  const auto before = hal::realtime_ns();
  ASSERT_EQ(tx->send(frame_with(0x1, 1)), SendResult::kSent);
  const auto got = rx->receive(1s);
  const auto after = hal::realtime_ns();
  ASSERT_TRUE(got.has_value());
  EXPECT_GE(got->stamp_ns, before);
  EXPECT_LE(got->stamp_ns, after);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(rx->receive(60ms).has_value());
  const auto waited = std::chrono::steady_clock::now() - start;
  EXPECT_GE(waited, 60ms);
  EXPECT_LT(waited, 2s);
}

TEST_F(VbusNodes, FdIsPollableWithEpoll) {
  auto tx = open_bus("vbus:poll");
  auto rx = open_bus("vbus:poll");
  const int ep = ::epoll_create1(EPOLL_CLOEXEC);
  epoll_event ev{};
  ev.events = EPOLLIN;
  ev.data.fd = rx->fd();
  ASSERT_EQ(::epoll_ctl(ep, EPOLL_CTL_ADD, rx->fd(), &ev), 0);
  ASSERT_EQ(tx->send(frame_with(0x42, 7)), SendResult::kSent);
  std::optional<CanFrame> got;
  for (int round = 0; round < 10 && !got; ++round) {  // the first wake may be the new connection
    epoll_event out{};
    ASSERT_EQ(::epoll_wait(ep, &out, 1, 1000), 1);
    got = rx->receive(0ns);
  }
  ::close(ep);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->id, 0x42U);
}

TEST_F(VbusNodes, ErrorFramesDriveBusStateAndAreDeliveredOnlyWhenAsked) {
  auto tx = open_bus("vbus:err");
  auto quiet = open_bus("vbus:err");
  BusOptions deliver;
  deliver.deliver_error_frames = true;
  auto loud = open_bus("vbus:err", deliver);
  ASSERT_EQ(tx->send(make_state_error_frame(BusState::kErrorPassive, 140, 0)), SendResult::kSent);
  ASSERT_EQ(tx->send(frame_with(0x5, 1)), SendResult::kSent);
  EXPECT_EQ(quiet->receive(1s).value_or(CanFrame{}).id, 0x5U);  // the error frame was consumed
  EXPECT_EQ(quiet->state(), BusState::kErrorPassive);
  EXPECT_EQ(quiet->counters().rx_error_frames, 1U);
  const auto first = loud->receive(1s);
  ASSERT_TRUE(first.has_value());
  EXPECT_TRUE(first->error);
  EXPECT_EQ(loud->state(), BusState::kErrorPassive);
  ASSERT_EQ(tx->send(make_state_error_frame(BusState::kBusOff, 255, 0)), SendResult::kSent);
  ASSERT_EQ(tx->send(make_restarted_error_frame()), SendResult::kSent);
  ASSERT_EQ(tx->send(frame_with(0x6, 2)), SendResult::kSent);
  EXPECT_EQ(quiet->receive(1s).value_or(CanFrame{}).id, 0x6U);
  EXPECT_EQ(quiet->state(), BusState::kErrorActive);
}

TEST_F(VbusNodes, MalformedDatagramIsCountedAndTheNodeCarriesOn) {
  auto rx = open_bus("vbus:junk");
  auto tx = open_bus("vbus:junk");
  std::string victim;
  for (const auto& e : std::filesystem::directory_iterator(root_ / "junk")) {
    victim = e.path().string();  // either node will do: both must survive
  }
  const int raw = ::socket(AF_UNIX, SOCK_SEQPACKET, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::strncpy(address.sun_path, victim.c_str(), sizeof address.sun_path - 1);
  ASSERT_EQ(::connect(raw, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  const char junk[] = "not a frame";
  ASSERT_GT(::send(raw, junk, sizeof junk, 0), 0);
  ::close(raw);
  ASSERT_EQ(tx->send(frame_with(0x9, 1)), SendResult::kSent);
  ASSERT_EQ(rx->send(frame_with(0xA, 1)), SendResult::kSent);
  EXPECT_EQ(rx->receive(1s).value_or(CanFrame{}).id, 0x9U);
  EXPECT_EQ(tx->receive(1s).value_or(CanFrame{}).id, 0xAU);
  EXPECT_FALSE(rx->receive(50ms).has_value());  // drains the junk connection too
  EXPECT_FALSE(tx->receive(50ms).has_value());
  EXPECT_EQ(rx->counters().rx_malformed + tx->counters().rx_malformed, 1U);
}

TEST_F(VbusNodes, StaleSocketOfACrashedNodeIsPrunedOnOpen) {
  std::filesystem::create_directories(root_ / "stale");
  const std::string path = (root_ / "stale" / "999999-deadbeef.sock").string();
  const int ghost = ::socket(AF_UNIX, SOCK_SEQPACKET, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::strncpy(address.sun_path, path.c_str(), sizeof address.sun_path - 1);
  ASSERT_EQ(::bind(ghost, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  ::close(ghost);  // the file stays, as after a SIGKILL
  auto node = open_bus("vbus:stale");
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_EQ(node->counters().peers_pruned, 1U);
  EXPECT_EQ(socket_files("stale"), 1U);
  node.reset();
  EXPECT_EQ(socket_files("stale"), 0U) << "a closed node removes its socket";
}

TEST_F(VbusNodes, SigkilledNodeDoesNotDisturbTheOthers) {
  ChildProcess victim({kNode, "idle", "vbus:kill"});
  ASSERT_TRUE(victim.started());
  ASSERT_NE(victim.read_until("ready", 5s).find("ready"), std::string::npos);
  auto tx = open_bus("vbus:kill");
  auto rx = open_bus("vbus:kill");
  ASSERT_EQ(tx->send(frame_with(0x1, 0)), SendResult::kSent);
  ASSERT_TRUE(rx->receive(1s).has_value());
  victim.signal(SIGKILL);
  EXPECT_EQ(victim.wait(5s), -SIGKILL);
  for (std::uint32_t i = 1; i <= 200; ++i)
    ASSERT_EQ(tx->send(frame_with(0x1, i)), SendResult::kSent);
  for (std::uint32_t i = 1; i <= 200; ++i) {
    const auto got = rx->receive(1s);
    ASSERT_TRUE(got.has_value()) << "frame " << i;
    ASSERT_EQ(seq_of(*got), i);
  }
  EXPECT_EQ(tx->counters().peers_pruned, 1U);
  EXPECT_EQ(tx->counters().peer_drops, 0U);
  EXPECT_EQ(socket_files("kill"), 2U) << "the dead node's socket file was removed";
}

TEST_F(VbusNodes, StoppedNodeLosesFramesButNeverStallsTheBus) {
  ChildProcess frozen({kNode, "idle", "vbus:stop"});
  ASSERT_NE(frozen.read_until("ready", 5s).find("ready"), std::string::npos);
  auto tx = open_bus("vbus:stop");
  auto rx = open_bus("vbus:stop");
  frozen.signal(SIGSTOP);
  constexpr std::uint32_t kFrames = 5000;
  std::atomic<std::uint32_t> received{0};
  std::atomic<bool> in_order{true};
  std::thread reader([&] {
    std::uint32_t expected = 0;
    while (expected < kFrames) {
      const auto got = rx->receive(2s);
      if (!got) break;
      if (seq_of(*got) != expected) in_order = false;
      ++expected;
      received = expected;
    }
  });
  for (std::uint32_t i = 0; i < kFrames; ++i) {
    ASSERT_EQ(tx->send(frame_with(0x2, i)), SendResult::kSent);
    // Pace against the live reader only: the stopped node must not slow anyone down.
    while (i + 1 > received.load() + 200) std::this_thread::yield();
  }
  reader.join();
  frozen.signal(SIGCONT);
  EXPECT_EQ(received.load(), kFrames);
  EXPECT_TRUE(in_order.load());
  EXPECT_GT(tx->counters().peer_drops, 0U) << "the stopped node's queue must have overflowed";
  EXPECT_LT(tx->counters().peer_drops, kFrames);
}

TEST_F(VbusNodes, OrderPerSenderIsKeptAndEveryLossIsCounted) {
  auto rx = open_bus("vbus:order");
  constexpr std::uint32_t kFrames = 20000;
  ChildProcess sender({kNode, "send", "vbus:order", std::to_string(kFrames)});
  std::uint32_t received = 0;
  std::uint32_t last = 0;
  bool in_order = true;
  while (auto got = rx->receive(500ms)) {
    const std::uint32_t seq = seq_of(*got);
    if (received > 0 && seq <= last) in_order = false;
    last = seq;
    ++received;
  }
  const std::string report = sender.read_until("peer_drops=", 5s);
  ASSERT_EQ(sender.wait(5s), 0) << report;
  unsigned long long tx_frames = 0, drops = 0;
  ASSERT_EQ(std::sscanf(report.c_str(), "tx_frames=%llu peer_drops=%llu", &tx_frames, &drops), 2)
      << report;
  EXPECT_TRUE(in_order);
  EXPECT_EQ(tx_frames, kFrames);
  EXPECT_EQ(received + drops, kFrames) << "every frame is either delivered or counted as dropped";
}

TEST_F(VbusNodes, RoundTripThroughAnotherProcess) {
  ChildProcess echo({kNode, "echo", "vbus:echo"});
  ASSERT_NE(echo.read_until("ready", 5s).find("ready"), std::string::npos);
  auto bus = open_bus("vbus:echo");
  const CanFilter replies[] = {CanFilter::standard(0x301)};
  bus->set_filters(replies);
  for (std::uint32_t i = 0; i < 50; ++i) {
    ASSERT_EQ(bus->send(frame_with(0x300, i)), SendResult::kSent);
    const auto got = bus->receive(2s);
    ASSERT_TRUE(got.has_value()) << "reply " << i;
    EXPECT_EQ(seq_of(*got), i);
  }
}

}  // namespace
}  // namespace zeus::can
