#include "zeus/vehicle/field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "zeus/dbc/codec.hpp"

namespace zeus::vehicle {
namespace {

// Raw integer bounds of a signal of `length` bits.
void raw_bounds(const dbc::Signal& signal, double& lo, double& hi) {
  const double span = std::ldexp(1.0, static_cast<int>(signal.length));
  if (signal.is_signed) {
    lo = -span / 2.0;
    hi = span / 2.0 - 1.0;
  } else {
    lo = 0.0;
    hi = span - 1.0;
  }
}

}  // namespace

double interpolate(const std::vector<std::pair<double, double>>& points, double x) {
  if (points.empty()) return 0.0;
  if (x <= points.front().first) return points.front().second;
  if (x >= points.back().first) return points.back().second;
  for (std::size_t i = 1; i < points.size(); ++i) {
    const auto& [x1, y1] = points[i];
    if (x <= x1) {
      const auto& [x0, y0] = points[i - 1];
      return y0 + (y1 - y0) * (x - x0) / (x1 - x0);
    }
  }
  return points.back().second;
}

double quantity_to_signal(const FieldSpec& spec, double quantity) {
  if (spec.constant) return *spec.constant;
  if (!spec.map.empty()) {
    const auto key = static_cast<int>(std::lround(quantity));
    for (const auto& [q, v] : spec.map) {
      if (q == key) return static_cast<double>(v);
    }
    return static_cast<double>(spec.map.front().second);
  }
  if (spec.threshold) {
    const bool on = (quantity >= 0.5) != spec.invert;
    return on ? *spec.threshold : 0.0;
  }
  if (spec.invert) return quantity >= 0.5 ? 0.0 : 1.0;
  if (!spec.table.empty()) return interpolate(spec.table, quantity);
  return quantity / spec.scale;
}

double signal_to_quantity(const FieldSpec& spec, double signal_value) {
  if (spec.constant) return *spec.constant;
  if (!spec.map.empty()) {
    const auto raw = static_cast<std::int64_t>(std::llround(signal_value));
    for (const auto& [q, v] : spec.map) {
      if (v == raw) return q;
    }
    return -1.0;  // a value the map does not know; callers treat it as "unknown"
  }
  if (spec.threshold) return ((signal_value >= *spec.threshold) != spec.invert) ? 1.0 : 0.0;
  if (spec.invert) return signal_value != 0.0 ? 0.0 : 1.0;
  if (!spec.inverse_table.empty()) return interpolate(spec.inverse_table, signal_value);
  return signal_value * spec.scale;
}

std::uint64_t signal_value_to_raw(const dbc::Signal& signal, const FieldSpec& spec, double value,
                                  bool& saturated) {
  saturated = false;
  if (!std::isfinite(value)) {
    saturated = true;
    value = 0.0;
  }
  if (!spec.raw && signal.has_range()) {
    const double clamped = std::clamp(value, signal.minimum, signal.maximum);
    saturated = saturated || clamped != value;
    value = clamped;
  }
  double raw = spec.raw ? std::round(value) : std::round((value - signal.offset) / signal.factor);
  double lo = 0.0;
  double hi = 0.0;
  raw_bounds(signal, lo, hi);
  const double clamped = std::clamp(raw, lo, hi);
  saturated = saturated || clamped != raw;
  const auto as_int = static_cast<std::int64_t>(clamped);
  const std::uint64_t mask =
      signal.length >= 64 ? ~std::uint64_t{0} : ((std::uint64_t{1} << signal.length) - 1);
  return static_cast<std::uint64_t>(as_int) & mask;
}

double raw_to_signal_value(const dbc::Signal& signal, const FieldSpec& spec,
                           std::uint64_t raw_bits) {
  if (spec.raw) {
    return signal.is_signed ? static_cast<double>(static_cast<std::int64_t>(raw_bits))
                            : static_cast<double>(raw_bits);
  }
  return dbc::raw_to_physical(signal, raw_bits);
}

void write_field(const dbc::Message& message, const FieldSpec& spec, double quantity,
                 dbc::CanFrame& frame, bool& saturated) {
  const auto raw = signal_value_to_raw(message.signals[spec.signal_index], spec,
                                       quantity_to_signal(spec, quantity), saturated);
  dbc::insert_raw(message, spec.signal_index, raw, frame.payload());
}

double read_field(const dbc::Message& message, const FieldSpec& spec, const dbc::CanFrame& frame) {
  const auto raw = dbc::extract_raw(message, spec.signal_index, frame.payload());
  return signal_to_quantity(spec,
                            raw_to_signal_value(message.signals[spec.signal_index], spec, raw));
}

dbc::CanFrame template_frame(const dbc::Message& message) {
  dbc::CanFrame frame;
  frame.id = message.id;
  frame.extended = message.extended;
  frame.fd = message.fd;
  frame.len = static_cast<std::uint8_t>(message.length);
  for (std::size_t i = 0; i < message.signals.size(); ++i) {
    const auto& signal = message.signals[i];
    if (signal.initial_raw && !signal.mux) {
      dbc::insert_raw(message, i, static_cast<std::uint64_t>(*signal.initial_raw), frame.payload());
    }
  }
  return frame;
}

}  // namespace zeus::vehicle
