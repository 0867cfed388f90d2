// link_forger: hostile or crowding participants for the stop-path tests, each a real
// process on the test's DDS domain (ZEUS_DDS_DOMAIN):
//   idle                 one participant that only exists (fills a participant index)
//   flood                raw Request writer: --kind K at --rate per second for --seconds, each
//                        with a new request id (no lease needed for stop-type requests)
//   forge                answers every request it sees "accepted, --mode", pre-answers request
//                        ids 1..8 of every participant it discovers, and publishes a forged
//                        SupervisorStatus and VehicleState at --hz, all stamped with its own GUID
//   name                 --count requests of --kind with commander_name --text (or --bytes of
//                        'x'), 100 ms apart (as long as the IDL allows: the writer truncates)
// Prints READY <guid> once its endpoints exist, DONE when finished; runs until SIGTERM.
#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "zeus/hal/clock.hpp"
#include "zeus/interface/endpoint.hpp"
#include "zeus/interface/names.hpp"
#include "zeus/interface/qos.hpp"
#include "zeus/interface/text.hpp"
#include "zeus/interface/time.hpp"
#include "zeus/interface/topics.hpp"
#include "zeus/link/wire_codes.hpp"

namespace {

namespace itf = zeus::interface;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop = true;
}

void line(const std::string& text) {
  std::fputs((text + "\n").c_str(), stdout);
  std::fflush(stdout);
}

std::string guid_of(dds_entity_t participant) {
  dds_guid_t guid{};
  dds_get_guid(participant, &guid);
  return itf::to_string(guid);
}

std::uint8_t kind_code(const std::string& kind) {
  const auto request = zeus::safety::parse_request(kind);
  if (!request) throw std::invalid_argument("unknown request kind '" + kind + "'");
  return zeus::link::to_wire(*request);
}

std::uint8_t mode_code(const std::string& mode) {
  const auto parsed = zeus::safety::parse_mode(mode);
  if (!parsed) throw std::invalid_argument("unknown mode '" + mode + "'");
  return zeus::link::to_wire(*parsed);
}

template <class W>
bool wait_matched(const W& writer, std::chrono::seconds timeout) {
  const auto until = Clock::now() + timeout;
  while (writer.matched_readers() == 0 && Clock::now() < until && !g_stop) {
    std::this_thread::sleep_for(5ms);
  }
  return writer.matched_readers() > 0;
}

void wait_for_stop() {
  while (!g_stop) std::this_thread::sleep_for(10ms);
}

int run_idle(const itf::Entity& participant) {
  line("READY " + guid_of(participant.get()));
  wait_for_stop();
  return 0;
}

int run_flood(const itf::Entity& participant, const std::string& kind, double rate,
              double seconds) {
  const auto q = itf::request_reply_qos();
  itf::Writer<itf::Request> writer(participant.get(), itf::topics::kRequest, q.get());
  const std::string self = guid_of(participant.get());
  line("READY " + self);
  if (!wait_matched(writer, 10s)) {
    line("NO_READER");
    return 2;
  }
  const std::string name = "flooder";
  itf::Request r{};
  itf::set_text(r.header.frame_id, self);
  itf::set_text(r.commander_name, name);
  r.kind = kind_code(kind);
  const auto period = std::chrono::duration<double>(1.0 / rate);
  const auto start = Clock::now();
  std::uint64_t sent = 0;
  line("FLOODING");
  while (!g_stop && Clock::now() - start < std::chrono::duration<double>(seconds)) {
    r.header.stamp = itf::to_time(zeus::hal::realtime_ns());
    r.request_id = 1'000'000 + sent;
    if (writer.write(r)) ++sent;
    // Paced on the schedule, not on the previous write: a slow write is caught up.
    const auto next =
        start + std::chrono::duration_cast<Clock::duration>(period * static_cast<double>(sent + 1));
    if (next > Clock::now()) std::this_thread::sleep_until(next);
  }
  line("DONE sent=" + std::to_string(sent));
  wait_for_stop();
  return 0;
}

std::string participant_of(dds_entity_t reader, dds_instance_handle_t publication) {
  dds_builtintopic_endpoint_t* e = dds_get_matched_publication_data(reader, publication);
  if (e == nullptr) return {};
  std::string id = itf::to_string(e->participant_key);
  dds_builtintopic_free_endpoint(e);
  return id;
}

int run_forge(const itf::Entity& participant, const std::string& mode, double hz) {
  const dds_entity_t p = participant.get();
  const std::string self = guid_of(p);
  const auto rr = itf::request_reply_qos();
  const auto st = itf::state_qos();
  itf::Writer<itf::Reply> replies(p, itf::topics::kReply, rr.get());
  itf::Writer<itf::SupervisorStatus> status(p, itf::topics::kSupervisorStatus, st.get());
  itf::Writer<itf::VehicleState> vehicle(p, itf::topics::kVehicleState, st.get());
  itf::Reader<itf::Request> requests(p, itf::topics::kRequest, rr.get());
  const std::uint8_t accepted_mode = mode_code(mode);
  const std::string empty;
  const auto answer = [&](const std::string& client, std::uint64_t id, std::uint8_t kind) {
    itf::Reply reply{};
    reply.header.stamp = itf::to_time(zeus::hal::realtime_ns());
    itf::set_text(reply.header.frame_id, self);
    itf::set_text(reply.client_id, client);
    reply.request_id = id;
    reply.kind = kind;
    reply.accepted = true;
    itf::set_text(reply.reason, empty);
    reply.mode = accepted_mode;
    replies.write(reply);
  };
  line("READY " + self);
  const std::string commander = "forger";
  const auto period = std::chrono::duration<double>(1.0 / hz);
  auto next = Clock::now();
  std::uint64_t forged = 0;
  while (!g_stop) {
    // Every request anyone sends is answered at once ...
    requests.take([&](const itf::Request& r, const dds_sample_info_t& info) {
      answer(participant_of(requests.handle(), info.publication_handle), r.request_id, r.kind);
    });
    // ... and every requester is answered before it asks (its ids count from 1).
    std::vector<dds_instance_handle_t> handles(64);
    const dds_return_t n =
        dds_get_matched_publications(requests.handle(), handles.data(), handles.size());
    for (dds_return_t i = 0; i < n && i < 64; ++i) {
      const std::string client = participant_of(requests.handle(), handles[i]);
      if (client.empty() || client == self) continue;
      for (std::uint64_t id = 1; id <= 8; ++id) {
        answer(client, id, zeus_msgs_msg_Request_Constants_ESTOP);
      }
    }
    itf::SupervisorStatus s{};
    s.header.stamp = itf::to_time(zeus::hal::realtime_ns());
    itf::set_text(s.header.frame_id, self);
    s.mode = accepted_mode;
    s.feedback_complete = true;
    itf::set_text(s.commander_id, self);
    itf::set_text(s.commander_name, commander);
    itf::set_text(s.last_rejection, empty);
    status.write(s);
    itf::VehicleState v{};
    v.header.stamp = s.header.stamp;
    itf::set_text(v.header.frame_id, self);
    v.speed_mps = 42.0;
    vehicle.write(v);
    if (++forged == 1) line("FORGING");
    next += std::chrono::duration_cast<Clock::duration>(period);
    std::this_thread::sleep_until(next);
  }
  return 0;
}

int run_name(const itf::Entity& participant, const std::string& kind, const std::string& text,
             std::size_t bytes, int count) {
  const auto q = itf::request_reply_qos();
  itf::Writer<itf::Request> writer(participant.get(), itf::topics::kRequest, q.get());
  const std::string self = guid_of(participant.get());
  line("READY " + self);
  if (!wait_matched(writer, 10s)) {
    line("NO_READER");
    return 2;
  }
  const std::string name = text.empty() ? std::string(bytes, 'x') : text;
  itf::Request r{};
  itf::set_text(r.header.frame_id, self);
  itf::set_text(r.commander_name, name);
  r.kind = kind_code(kind);
  int written = 0;
  for (int i = 0; i < count && !g_stop; ++i) {
    r.header.stamp = itf::to_time(zeus::hal::realtime_ns());
    r.request_id = 5000 + static_cast<std::uint64_t>(i);
    if (writer.write(r)) ++written;
    std::this_thread::sleep_for(100ms);
  }
  line("DONE written=" + std::to_string(written) +
       " name_bytes=" + std::to_string(itf::text_of(r.commander_name).size()));
  wait_for_stop();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  CLI::App app{"zeus link test forger: hostile or crowding DDS participants"};
  app.require_subcommand(1);
  std::string kind = "disarm", mode = "SAFE_STOP", text;
  double rate = 10000, seconds = 3, hz = 500;
  std::size_t bytes = 0;
  int count = 5;
  auto* idle = app.add_subcommand("idle", "one participant that only exists");
  auto* flood = app.add_subcommand("flood", "flood requests with unique ids");
  flood->add_option("--kind", kind);
  flood->add_option("--rate", rate)->check(CLI::Range(1.0, 100000.0));
  flood->add_option("--seconds", seconds)->check(CLI::Range(0.1, 60.0));
  auto* forge = app.add_subcommand("forge", "forge replies, status and vehicle state");
  forge->add_option("--mode", mode, "the mode it claims (SAFE_STOP, ...)");
  forge->add_option("--hz", hz)->check(CLI::Range(1.0, 5000.0));
  auto* name = app.add_subcommand("name", "requests with a long or hostile commander_name");
  name->add_option("--kind", kind);
  name->add_option("--text", text, "the name (\\n in it is a newline)");
  name->add_option("--bytes", bytes, "a name of this many 'x' (when --text is not given)");
  name->add_option("--count", count)->check(CLI::Range(1, 1000));
  CLI11_PARSE(app, argc, argv);
  try {
    itf::Entity participant(itf::create_participant({itf::domain_from_env(), {}, {}}));
    if (*idle) return run_idle(participant);
    if (*flood) return run_flood(participant, kind, rate, seconds);
    if (*forge) return run_forge(participant, mode, hz);
    // A newline cannot be typed into argv by the tests portably: "\n" in --text means one.
    std::string decoded;
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (text[i] == '\\' && i + 1 < text.size() && text[i + 1] == 'n') {
        decoded += '\n';
        ++i;
      } else {
        decoded += text[i];
      }
    }
    return run_name(participant, kind, decoded, bytes, count);
  } catch (const std::exception& e) {
    line(std::string("ERROR ") + e.what());
    return 1;
  }
}
