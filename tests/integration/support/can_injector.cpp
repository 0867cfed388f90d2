#include "can_injector.hpp"

#include <gtest/gtest.h>

#include "zeus/can/open_bus.hpp"
#include "zeus/dbc/integrity.hpp"

namespace zeus::itest {

CanInjector::CanInjector(Bench& bench) : bench_(bench), bus_(can::open_bus(bench.bus_uri())) {}

dbc::CanFrame CanInjector::frame(const std::string& message,
                                 const std::vector<dbc::SignalAssignment>& signals) const {
  const dbc::Message* m = bench_.profile().car.dbc->find_message(message);
  EXPECT_NE(m, nullptr) << message;
  if (m == nullptr) return {};
  dbc::EncodeOptions options;
  options.counter = next_counter(*m);
  auto encoded = dbc::encode_frame(*m, signals, options);
  EXPECT_TRUE(encoded.ok()) << message;
  return encoded.ok() ? encoded.value() : dbc::CanFrame{};
}

void CanInjector::send(const dbc::CanFrame& frame) {
  ASSERT_EQ(bus_->send(frame), can::SendResult::kSent) << bus_->last_error();
}

std::uint64_t CanInjector::next_counter(const dbc::Message& m) const {
  const auto frames = bench_.probe().frames();
  for (auto it = frames.rbegin(); it != frames.rend(); ++it) {
    if (it->id != m.id || it->extended != m.extended || it->error) continue;
    if (const auto counter = dbc::counter_value(m, *it)) return dbc::next_counter(m, *counter);
  }
  return 0;
}

}  // namespace zeus::itest
