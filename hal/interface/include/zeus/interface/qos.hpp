// The QoS of every zeus topic, in one place (documented in docs/link.md):
//   commands   reliable, keep-last 1, deadline, liveliness MANUAL_BY_PARTICIPANT with a lease
//   heartbeat  reliable, keep-last 1, same liveliness (the client's background thread writes it)
//   requests / replies  reliable, keep-last 16, volatile
//   state / supervisor status  reliable, transient-local, keep-last 1 (late joiners get the last)
//   sensors    best-effort, keep-last (depth 2 on readers so one slow callback does not drop)
//   tf_static  reliable, transient-local, keep-last 1: ROS 2's static broadcaster's QoS, all
//              transforms in its one sample, so a late joiner gets them all
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <memory>

namespace zeus::interface {

struct QosDeleter {
  void operator()(dds_qos_t* qos) const { dds_delete_qos(qos); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

struct LinkTiming {
  // The client promises a command (or heartbeat) at least this often while it drives; the
  // daemon's command reader reports a missed deadline otherwise.
  std::int64_t command_deadline_ns = 100'000'000;
  // The client's liveliness lease: if its process dies or the network drops, the daemon sees
  // the liveliness lost within this time.
  std::int64_t liveliness_lease_ns = 100'000'000;
  // The daemon accepts clients whose lease is at most this long (DDS matching rule).
  std::int64_t max_client_lease_ns = 1'000'000'000;
};

QosPtr command_writer_qos(const LinkTiming& timing);
QosPtr command_reader_qos(const LinkTiming& timing);
QosPtr heartbeat_writer_qos(const LinkTiming& timing);
QosPtr heartbeat_reader_qos(const LinkTiming& timing);
QosPtr request_reply_qos();
QosPtr state_qos();
QosPtr static_transform_qos();
QosPtr sensor_writer_qos();
QosPtr sensor_reader_qos();

}  // namespace zeus::interface
