// A separate process on a bus, for the multi-process tests: the tests start it, stop it, kill it.
//   vbus_test_node idle URI            open, print "ready", sleep until killed
//   vbus_test_node send URI N          send N frames id 0x100, data = 32-bit sequence; print
//   counters vbus_test_node echo URI            print "ready"; answer every frame with id+1, same
//   data
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <thread>

#include "zeus/can/open_bus.hpp"

namespace {

using zeus::can::CanFrame;

int run(const std::string& mode, const std::string& uri, std::uint32_t count) {
  auto bus = zeus::can::open_bus(uri);
  if (mode == "idle") {
    std::printf("ready\n");
    std::fflush(stdout);
    for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
  }
  if (mode == "send") {
    for (std::uint32_t seq = 0; seq < count; ++seq) {
      CanFrame frame;
      frame.id = 0x100;
      frame.len = 4;
      for (int b = 0; b < 4; ++b) frame.data[b] = static_cast<std::uint8_t>(seq >> (8 * b));
      (void)bus->send(frame);
    }
    const auto c = bus->counters();
    std::printf("tx_frames=%llu peer_drops=%llu\n", static_cast<unsigned long long>(c.tx_frames),
                static_cast<unsigned long long>(c.peer_drops));
    return 0;
  }
  std::printf("ready\n");
  std::fflush(stdout);
  for (;;) {
    if (auto frame = bus->receive(std::chrono::seconds(10))) {
      frame->id = (frame->id + 1) & CanFrame::kMaxStandardId;
      (void)bus->send(*frame);
    } else {
      return 0;  // ten silent seconds: the test is over
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vbus test node"};
  std::string mode;
  std::string uri;
  std::uint32_t count = 0;
  app.add_option("mode", mode)->required()->check(CLI::IsMember({"idle", "send", "echo"}));
  app.add_option("uri", uri)->required();
  app.add_option("count", count);
  CLI11_PARSE(app, argc, argv);
  try {
    return run(mode, uri, count);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vbus_test_node: %s\n", e.what());
    return 2;
  }
}
