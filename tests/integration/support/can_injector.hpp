// A node of the test on the bench's bus sending frames of the profile's DBC with a valid
// counter and checksum: an attacker, or a second device wired to the same bus.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "bench.hpp"
#include "zeus/can/can_bus.hpp"
#include "zeus/dbc/codec.hpp"

namespace zeus::itest {

class CanInjector {
 public:
  explicit CanInjector(Bench& bench);

  // `message` with `signals` and the counter following the newest frame of that id recorded
  // on the bus (zeusd's own, or the ECU's for a report): a receiver checking counters sees
  // nothing wrong with it.
  dbc::CanFrame frame(const std::string& message,
                      const std::vector<dbc::SignalAssignment>& signals) const;
  void send(const dbc::CanFrame& frame);

 private:
  std::uint64_t next_counter(const dbc::Message& m) const;

  Bench& bench_;
  std::unique_ptr<can::CanBus> bus_;
};

}  // namespace zeus::itest
