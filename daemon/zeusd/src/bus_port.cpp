#include "zeus/daemon/bus_port.hpp"

#include <chrono>
#include <utility>

#include "zeus/daemon/event_loop.hpp"
#include "zeus/hal/clock.hpp"

namespace zeus::daemon {

BusPort::BusPort(std::unique_ptr<can::CanBus> bus, std::span<const safety::TxMessage> own_tx,
                 vehicle_adapter::FeedbackDecoder& decoder, BusRecorder& recorder)
    : bus_(std::move(bus)), intake_(own_tx), decoder_(decoder), recorder_(recorder) {}

void BusPort::drain() {
  intake_.begin_drain({hal::monotonic_ns(), hal::realtime_ns()});
  while (auto frame = bus_->receive(std::chrono::nanoseconds(0))) {
    recorder_.write(*frame, FrameOrigin::kReceived);
    intake_.on_bus_state(bus_->state());
    const std::int64_t received_ns = intake_.on_frame(*frame);
    if (auto event = decoder_.decode(*frame, received_ns)) {
      rx_events_.push_back(*event);
      report_changed_ = true;
    }
  }
  intake_.on_bus_state(bus_->state());  // error frames consumed by the last receive
}

void BusPort::fill(safety::Inputs& inputs) const {
  if (report_changed_) inputs.report = decoder_.report();
  inputs.rx_events = rx_events_;
  inputs.foreign_frames = intake_.foreign_frames();
  inputs.foreign_id = intake_.foreign_id();
  inputs.bus_health = intake_.bus_health();
}

void BusPort::end_step() {
  rx_events_.clear();
  intake_.end_step(bus_->state());
  report_changed_ = false;
}

void BusPort::send(const safety::Outputs& outputs, StepLog& log) {
  const std::int64_t wall_ns = hal::realtime_ns();
  for (const auto& frame : outputs.frames) {
    const can::SendResult sent = bus_->send(frame);
    if (sent == can::SendResult::kSent || sent == can::SendResult::kQueued) {
      dbc::CanFrame stamped = frame;
      stamped.stamp_ns = wall_ns;
      recorder_.write(stamped, FrameOrigin::kSent);
    } else {
      ++tx_failures_;
      log.warn("tx_failed id=0x{:X} result={} error=\"{}\"", frame.id, can::to_string(sent),
               bus_->last_error());
    }
  }
}

}  // namespace zeus::daemon
