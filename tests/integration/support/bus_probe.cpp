#include "bus_probe.hpp"

#include "zeus/can/open_bus.hpp"
#include "zeus/dbc/codec.hpp"

namespace zeus::itest {

BusProbe::BusProbe(const std::string& bus_uri, std::shared_ptr<const dbc::Database> dbc)
    : bus_(can::open_bus(bus_uri)), dbc_(std::move(dbc)) {
  thread_ = std::thread([this] {
    while (!stop_.load()) {
      if (auto frame = bus_->receive(std::chrono::milliseconds(20))) {
        std::lock_guard lock(mutex_);
        frames_.push_back(*frame);
      }
    }
  });
}

BusProbe::~BusProbe() {
  stop_ = true;
  thread_.join();
}

std::vector<dbc::CanFrame> BusProbe::frames() const {
  std::lock_guard lock(mutex_);
  return frames_;
}

std::size_t BusProbe::size() const {
  std::lock_guard lock(mutex_);
  return frames_.size();
}

std::vector<dbc::CanFrame> BusProbe::frames_since(std::size_t first) const {
  std::lock_guard lock(mutex_);
  if (first >= frames_.size()) return {};
  return {frames_.begin() + static_cast<std::ptrdiff_t>(first), frames_.end()};
}

const dbc::Message* BusProbe::message(const std::string& name) const {
  return dbc_->find_message(name);
}

std::vector<BusProbe::Sample> BusProbe::signal(const std::string& message_name,
                                               const std::string& signal_name,
                                               std::int64_t since_wall_ns) const {
  std::vector<Sample> samples;
  const dbc::Message* m = message(message_name);
  if (m == nullptr) return samples;
  const auto index = m->signal_index(signal_name);
  if (!index) return samples;
  for (const auto& frame : frames()) {
    if (frame.id != m->id || frame.extended != m->extended || frame.stamp_ns < since_wall_ns) {
      continue;
    }
    const auto raw = dbc::extract_raw(*m, *index, frame.payload());
    samples.push_back({frame.stamp_ns, dbc::raw_to_physical(m->signals[*index], raw)});
  }
  return samples;
}

}  // namespace zeus::itest
