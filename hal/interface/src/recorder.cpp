#include "zeus/interface/recorder.hpp"

#include <dds/ddsi/ddsi_serdata.h>
#include <fmt/format.h>

#include <cstdio>
#include <mutex>
#include <nlohmann/json.hpp>

#include "zeus/hal/clock.hpp"
#include "zeus/hal/priority_mutex.hpp"
#include "zeus/interface/endpoint.hpp"
#include "zeus/interface/ros2_schemas.hpp"

namespace zeus::interface {

struct Recorder::State {
  RecorderConfig config;
  dds_entity_t participant = 0;
  dds_entity_t publications = 0;  // the builtin topic announcing every writer
  dds_entity_t waitset = 0;
  std::atomic<bool> stop{false};

  mutable hal::PriorityMutex mutex;  // guards everything below (the thread writes, stats() reads)
  std::unique_ptr<hal::McapWriter> writer;
  int file_index = 0;
  struct Topic {
    const Ros2Type* type;
    dds_entity_t reader;
    std::uint16_t channel = 0;
    std::uint32_t sequence = 0;
    std::string name;
  };
  std::map<std::string, Topic> topics;
  std::map<std::string, std::uint16_t, std::less<>> buses;  // CAN bus -> channel
  std::uint16_t can_schema = 0;
  std::uint32_t can_sequence = 0;
  RecorderStats stats;
  std::string error;  // what stopped the thread, rethrown by stop()
  std::vector<std::uint8_t> buffer;

  // CAN frames handed over by record_can_frame, taken by the recorder's thread: their own
  // lock, so the caller never waits behind a chunk being compressed or written.
  struct PendingFrame {
    dbc::CanFrame frame;
    std::uint16_t bus;  // index into bus_names
    bool sent;
  };
  hal::PriorityMutex pending_mutex;
  std::vector<PendingFrame> pending;  // reserved to kMaxPendingCanFrames: no allocation
  std::vector<std::string> bus_names;
  std::uint64_t can_dropped = 0;
  std::vector<PendingFrame> taken;  // the thread's side of the swap (same capacity)
  std::vector<std::string> taken_bus_names;

  void open_file() {
    const auto path = config.dir / fmt::format("{}_{:03}.mcap", config.prefix, file_index++);
    hal::McapOptions options;
    options.compression = config.compression;
    writer = std::make_unique<hal::McapWriter>(path, options);
    stats.files.push_back(path);
    // Every known topic again in the new file, so each file stands alone.
    for (auto& [name, topic] : topics) add_channel(topic);
    can_schema = 0;
    for (auto& [bus, channel] : buses) channel = add_can_channel(bus);
  }
  std::uint16_t add_can_channel(std::string_view bus) {
    if (can_schema == 0)
      can_schema = writer->add_schema("zeus_msgs/CanFrame", "jsonschema", kCanFrameSchema);
    return writer->add_channel(can_schema, "can/" + std::string(bus), "json");
  }
  static constexpr std::string_view kCanFrameSchema = R"({
  "title": "zeus_msgs/CanFrame",
  "type": "object",
  "properties": {
    "stamp_ns": {"type": "integer", "description": "CLOCK_REALTIME receive or send time"},
    "id": {"type": "integer"},
    "extended": {"type": "boolean"},
    "fd": {"type": "boolean"},
    "remote": {"type": "boolean"},
    "error": {"type": "boolean"},
    "data": {"type": "array", "items": {"type": "integer", "minimum": 0, "maximum": 255}},
    "direction": {"type": "string", "enum": ["T", "R"]}
  },
  "required": ["stamp_ns", "id", "extended", "data", "direction"]
})";
  void add_channel(Topic& topic) {
    const std::uint16_t schema =
        writer->add_schema(topic.type->ros2_name, "ros2msg", topic.type->definition);
    topic.channel = writer->add_channel(schema, topic.name, "cdr");
  }

  // New writers on rt/ topics of a known type: a reader for each topic, once.
  void discover() {
    void* samples[16] = {};
    dds_sample_info_t infos[16];
    const int n = dds_take(publications, samples, infos, 16, 16);
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto* endpoint = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
      const std::string name = endpoint->topic_name;
      if (name.rfind("rt/", 0) != 0 || topics.count(name)) continue;
      const Ros2Type* type = find_ros2_type(endpoint->type_name);
      if (!type) continue;
      const dds_entity_t topic = create_topic(participant, type->descriptor, name);
      dds_qos_t* qos = dds_create_qos();
      // Best effort takes from reliable and best-effort writers alike; a deep history so a
      // burst between two waits is not lost. A writer that keeps its samples for late joiners
      // (transient local: rt/tf_static, written once at start-up, state and status) is read
      // reliably and transient local, so the recording holds what it published before the
      // recorder joined.
      dds_durability_kind_t durability = DDS_DURABILITY_VOLATILE;
      if (endpoint->qos != nullptr && dds_qget_durability(endpoint->qos, &durability) &&
          durability == DDS_DURABILITY_TRANSIENT_LOCAL) {
        dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(10));
        dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
      } else {
        dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
      }
      dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 64);
      const dds_entity_t reader = dds_create_reader(participant, topic, qos, nullptr);
      dds_delete_qos(qos);
      if (reader < 0) continue;
      dds_set_status_mask(reader, DDS_DATA_AVAILABLE_STATUS);
      dds_waitset_attach(waitset, reader, reader);
      Topic t{type, reader, 0, 0, name};
      add_channel(t);
      topics.emplace(name, std::move(t));
    }
    if (n > 0) dds_return_loan(publications, samples, n);
  }

  void drain(Topic& topic) {
    struct ddsi_serdata* data[16];
    dds_sample_info_t infos[16];
    for (;;) {
      const dds_return_t n = dds_takecdr(topic.reader, data, 16, infos, DDS_ANY_STATE);
      if (n <= 0) return;
      for (int i = 0; i < n; ++i) {
        if (infos[i].valid_data) {
          const std::uint32_t size = ddsi_serdata_size(data[i]);
          buffer.resize(size);
          ddsi_serdata_to_ser(data[i], 0, size, buffer.data());
          const auto now = static_cast<std::uint64_t>(hal::realtime_ns());
          const auto sent = infos[i].source_timestamp > 0
                                ? static_cast<std::uint64_t>(infos[i].source_timestamp)
                                : now;
          writer->write(topic.channel, topic.sequence++, now, sent, buffer);
          ++stats.messages;
          stats.bytes += size;
          ++stats.per_topic[topic.name];
        }
        ddsi_serdata_unref(data[i]);
      }
      if (writer->bytes_written() >= config.rotate_bytes) {
        writer->close();
        open_file();
      }
    }
  }

  // The frames queued since the last call, written in order (under `mutex`).
  void write_pending_frames() {
    {
      std::lock_guard lock(pending_mutex);
      taken.swap(pending);
      if (bus_names.size() != taken_bus_names.size()) taken_bus_names = bus_names;
      stats.can_frames_dropped = can_dropped;
    }
    for (const PendingFrame& p : taken) write_can_frame(taken_bus_names.at(p.bus), p.frame, p.sent);
    taken.clear();
  }

  void write_can_frame(const std::string& bus, const dbc::CanFrame& frame, bool sent) {
    auto it = buses.find(bus);
    if (it == buses.end()) it = buses.emplace(bus, add_can_channel(bus)).first;
    const nlohmann::json message = {
        {"stamp_ns", frame.stamp_ns},
        {"id", frame.id},
        {"extended", frame.extended},
        {"fd", frame.fd},
        {"remote", frame.remote},
        {"error", frame.error},
        {"data", std::vector<int>(frame.data.begin(), frame.data.begin() + frame.len)},
        {"direction", sent ? "T" : "R"}};
    const std::string text = message.dump();
    const auto now = static_cast<std::uint64_t>(hal::realtime_ns());
    const auto stamp = frame.stamp_ns > 0 ? static_cast<std::uint64_t>(frame.stamp_ns) : now;
    writer->write(it->second, can_sequence++, stamp, stamp,
                  {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
    ++stats.messages;
    stats.bytes += text.size();
    ++stats.per_topic["can/" + bus];
  }

  void run() {
    while (!stop) {
      dds_attach_t triggered[64];
      dds_waitset_wait(waitset, triggered, 64, DDS_MSECS(100));
      std::lock_guard lock(mutex);
      discover();
      for (auto& [name, topic] : topics) drain(topic);
      write_pending_frames();
    }
  }
};

Recorder::Recorder(RecorderConfig config) : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.config = std::move(config);
  s.pending.reserve(kMaxPendingCanFrames);
  s.taken.reserve(kMaxPendingCanFrames);
  std::error_code ec;
  std::filesystem::create_directories(s.config.dir, ec);
  if (ec)
    throw hal::McapError(s.config.dir.string() + ": cannot create the directory: " + ec.message());
  s.open_file();
  s.participant = create_participant(s.config.dds);
  s.publications = check_dds(
      dds_create_reader(s.participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr),
      "dds_create_reader DCPSPublication");
  s.waitset = check_dds(dds_create_waitset(s.participant), "dds_create_waitset");
  dds_set_status_mask(s.publications, DDS_DATA_AVAILABLE_STATUS);
  dds_waitset_attach(s.waitset, s.publications, s.publications);
  thread_ = std::thread([state = state_.get()] {
    try {
      state->run();
    } catch (const std::exception& e) {
      std::lock_guard lock(state->mutex);
      state->error = e.what();
    }
  });
}

Recorder::~Recorder() {
  try {
    stop();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "recorder: %s\n", e.what());
  }
}

void Recorder::stop() {
  State& s = *state_;
  if (!thread_.joinable()) return;
  s.stop = true;
  dds_waitset_set_trigger(s.waitset, true);
  thread_.join();
  {
    std::lock_guard lock(s.mutex);
    for (auto& [name, topic] : s.topics) s.drain(topic);  // what arrived while stopping
    s.write_pending_frames();
    s.writer->close();
  }
  dds_delete(s.participant);
  if (!s.error.empty()) throw hal::McapError(s.error);
}

void Recorder::record_can_frame(std::string_view bus, const dbc::CanFrame& frame, bool sent) {
  State& s = *state_;
  if (s.stop) return;
  std::lock_guard lock(s.pending_mutex);
  std::size_t index = 0;
  while (index < s.bus_names.size() && s.bus_names[index] != bus) ++index;
  if (index == s.bus_names.size()) s.bus_names.emplace_back(bus);  // once per bus
  if (s.pending.size() >= kMaxPendingCanFrames) {
    ++s.can_dropped;
    return;
  }
  s.pending.push_back({frame, static_cast<std::uint16_t>(index), sent});
}

RecorderStats Recorder::stats() const {
  std::lock_guard lock(state_->mutex);
  return state_->stats;
}

}  // namespace zeus::interface
