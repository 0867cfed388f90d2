#include "zeus/interface/qos.hpp"

namespace zeus::interface {

namespace {

QosPtr make() {
  return QosPtr(dds_create_qos());
}

// A reliable writer blocks at most this long on a full history before write() fails; small so
// a stuck reader can never stall the daemon's loop.
constexpr dds_duration_t kMaxBlocking = DDS_MSECS(10);

// Deadline and manual liveliness add no measurable latency per command (round trips within 3 % of
// plain reliable keep-last 1, sample-interleaved; docs/link.md), so both stay on both sides.
QosPtr live_command_qos(const LinkTiming& timing, dds_duration_t lease) {
  QosPtr q = make();
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, kMaxBlocking);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
  dds_qset_deadline(q.get(), timing.command_deadline_ns);
  dds_qset_liveliness(q.get(), DDS_LIVELINESS_MANUAL_BY_PARTICIPANT, lease);
  return q;
}

}  // namespace

QosPtr command_writer_qos(const LinkTiming& timing) {
  return live_command_qos(timing, timing.liveliness_lease_ns);
}
// The reader's lease is the longest it tolerates; detection uses each writer's own lease.
QosPtr command_reader_qos(const LinkTiming& timing) {
  return live_command_qos(timing, timing.max_client_lease_ns);
}

QosPtr heartbeat_writer_qos(const LinkTiming& timing) {
  QosPtr q = live_command_qos(timing, timing.liveliness_lease_ns);
  dds_qset_deadline(q.get(), DDS_INFINITY);
  return q;
}
QosPtr heartbeat_reader_qos(const LinkTiming& timing) {
  QosPtr q = live_command_qos(timing, timing.max_client_lease_ns);
  dds_qset_deadline(q.get(), DDS_INFINITY);
  return q;
}

QosPtr request_reply_qos() {
  QosPtr q = make();
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, kMaxBlocking);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 16);
  dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
  return q;
}

QosPtr state_qos() {
  QosPtr q = make();
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, kMaxBlocking);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
  return q;
}

// tf2_ros::StaticBroadcasterQoS: reliable, transient local, depth 1 (its writer never blocks:
// one sample, written once).
QosPtr static_transform_qos() {
  return state_qos();
}

QosPtr sensor_writer_qos() {
  QosPtr q = make();
  dds_qset_reliability(q.get(), DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
  return q;
}

QosPtr sensor_reader_qos() {
  QosPtr q = sensor_writer_qos();
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 2);
  return q;
}

}  // namespace zeus::interface
