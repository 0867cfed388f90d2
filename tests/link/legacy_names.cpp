// link_legacy_names: --count Request samples with a commander_name of --bytes 'x', written with
// the unbounded Request type (idl/legacy_request.idl), 100 ms apart, on the
// test's DDS domain (ZEUS_DDS_DOMAIN). Prints READY, then DONE written=N; runs until SIGTERM.
// Only Cyclone's C API and zeus's loopback configuration: it must not link zeus's own types.
// With zeus's bounded types Cyclone does not even match it (matched=0 after 3 s): either way
// nothing it writes reaches zeusd's code.
#include <dds/dds.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "legacy_request.h"
#include "zeus/interface/dds_config.hpp"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop = true;
}
void line(const std::string& text) {
  std::fputs((text + "\n").c_str(), stdout);
  std::fflush(stdout);
}
}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  if (argc != 3) {
    std::fprintf(stderr, "usage: link_legacy_names BYTES COUNT\n");
    return 3;
  }
  const std::size_t bytes = std::strtoull(argv[1], nullptr, 10);
  const int count = std::atoi(argv[2]);
  const dds_entity_t p =
      zeus::interface::create_participant({zeus::interface::domain_from_env(), {}, {}});
  const dds_entity_t topic =
      dds_create_topic(p, &zeus_msgs_msg_dds__Request__desc, "rt/zeus/request", nullptr, nullptr);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 16);
  const dds_entity_t writer = dds_create_writer(p, topic, qos, nullptr);
  dds_delete_qos(qos);
  if (topic < 0 || writer < 0) {
    line("ERROR cannot create the writer");
    return 1;
  }
  line("READY");
  dds_publication_matched_status_t matched{};
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while (matched.current_count == 0 && std::chrono::steady_clock::now() < until) {
    dds_get_publication_matched_status(writer, &matched);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::string name(bytes, 'x');
  std::string frame = "legacy";
  zeus_msgs_msg_dds__Request_ r{};
  r.header.frame_id = frame.data();
  r.commander_name = name.data();
  r.kind = 2;  // disarm: allowed from anyone, so it reaches the safety core (and its log line)
  int written = 0;
  for (int i = 0; i < count && !g_stop; ++i) {
    r.request_id = 7000 + static_cast<std::uint64_t>(i);
    if (dds_write(writer, &r) == DDS_RETCODE_OK) ++written;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  line("DONE written=" + std::to_string(written) +
       " matched=" + std::to_string(matched.current_count));
  while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  dds_delete(p);
  return 0;
}
