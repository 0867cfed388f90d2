// zeusd's end of the vehicle bus, for the control loop: drains what arrived (as it arrives, and
// once more at the start of each step) into the profile's feedback decoder and BusIntake, hands
// a step its bus inputs, sends the frames the safety core returned, and records both directions.
// Not thread-safe: every call under the step mutex.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "zeus/can/can_bus.hpp"
#include "zeus/daemon/bus_intake.hpp"
#include "zeus/daemon/bus_recorder.hpp"
#include "zeus/daemon/step_log.hpp"
#include "zeus/safety/core.hpp"
#include "zeus/vehicle_adapter/decoder.hpp"

namespace zeus::daemon {

class BusPort {
 public:
  // `own_tx`: zeusd's TX whitelist (a received frame with one of its ids has another sender).
  // `decoder` and `recorder` must outlive the port.
  BusPort(std::unique_ptr<can::CanBus> bus, std::span<const safety::TxMessage> own_tx,
          vehicle_adapter::FeedbackDecoder& decoder, BusRecorder& recorder);

  int fd() const { return bus_->fd(); }

  // Takes every frame waiting. Feedback is stamped with its receive time (kernel / vbus stamp),
  // not the drain time: a frame that waited in the queue while zeusd stalled must look as old
  // as it is.
  void drain();
  // What arrived since the previous step, into `inputs` (feedback, the newest report if one
  // arrived, foreign frames, bus health); the spans stay valid until end_step().
  void fill(safety::Inputs& inputs) const;
  // The core has decided: the next step's inputs start empty.
  void end_step();
  // Sends the step's frames; a frame the bus would not take is counted and logged.
  void send(const safety::Outputs& outputs, StepLog& log);

  const safety::VehicleReport& report() const { return decoder_.report(); }
  can::CanCounters counters() const { return bus_->counters(); }
  std::uint64_t tx_failures() const { return tx_failures_; }

 private:
  std::unique_ptr<can::CanBus> bus_;
  BusIntake intake_;
  vehicle_adapter::FeedbackDecoder& decoder_;
  BusRecorder& recorder_;
  std::vector<safety::RxEvent> rx_events_;
  bool report_changed_ = false;
  std::uint64_t tx_failures_ = 0;
};

}  // namespace zeus::daemon
