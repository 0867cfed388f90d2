// The numeric mapping between a quantity and a DBC signal (FieldSpec), both directions: the
// daemon encodes commands and decodes reports, the simulator does the reverse, with one code.
#pragma once

#include <cstdint>

#include "zeus/dbc/can_frame.hpp"
#include "zeus/dbc/model.hpp"
#include "zeus/vehicle/profile.hpp"

namespace zeus::vehicle {

// Quantity -> signal value (DBC physical, or raw integer when spec.raw).
double quantity_to_signal(const FieldSpec& spec, double quantity);
// Signal value -> quantity.
double signal_to_quantity(const FieldSpec& spec, double signal_value);

// Signal value -> raw bits for insert_raw, saturated to what the signal can hold and to its
// DBC [min|max] range (when it has one). `saturated` is set when it had to.
std::uint64_t signal_value_to_raw(const dbc::Signal& signal, const FieldSpec& spec, double value,
                                  bool& saturated);
// Raw bits (as the codec extracts them) -> signal value.
double raw_to_signal_value(const dbc::Signal& signal, const FieldSpec& spec,
                           std::uint64_t raw_bits);

// One field in a frame: quantity -> raw bits written (saturating, reported), and back.
void write_field(const dbc::Message& message, const FieldSpec& spec, double quantity,
                 dbc::CanFrame& frame, bool& saturated);
double read_field(const dbc::Message& message, const FieldSpec& spec, const dbc::CanFrame& frame);

// A frame of `message` with every signal at its start value (GenSigStartValue, else 0).
dbc::CanFrame template_frame(const dbc::Message& message);

// Piecewise-linear interpolation over (x, y) points sorted by x, ends held.
double interpolate(const std::vector<std::pair<double, double>>& points, double x);

}  // namespace zeus::vehicle
