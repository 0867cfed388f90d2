#include "zeus/vehicle_adapter/tx_decoder.hpp"

#include <algorithm>
#include <cmath>

#include "zeus/dbc/codec.hpp"
#include "zeus/dbc/integrity.hpp"
#include "zeus/vehicle/field.hpp"
#include "zeus/vehicle_adapter/encoder.hpp"

namespace zeus::vehicle_adapter {
namespace {

using vehicle::CommandQuantity;
using vehicle::FieldSpec;
using vehicle::Profile;

std::uint64_t mask(const dbc::Signal& signal) {
  return signal.length >= 64 ? ~std::uint64_t{0} : ((std::uint64_t{1} << signal.length) - 1);
}

// How far a correct encoder's frame may be off: its value is rounded to the nearest raw step,
// so half a step times the quantity's slope over the signal value (the steepest segment of a
// table). Flags and enumerations are exact.
double half_step(const dbc::Signal& signal, const FieldSpec& spec) {
  if (!spec.map.empty() || spec.threshold || spec.invert) return 0.0;
  const double step = spec.raw ? 1.0 : std::fabs(signal.factor);
  double slope = std::fabs(spec.scale);
  if (!spec.inverse_table.empty()) {
    slope = 0.0;
    for (std::size_t i = 1; i < spec.inverse_table.size(); ++i) {
      const auto& [v0, q0] = spec.inverse_table[i - 1];
      const auto& [v1, q1] = spec.inverse_table[i];
      slope = std::max(slope, std::fabs((q1 - q0) / (v1 - v0)));
    }
  }
  return 0.5 * step * slope * (1.0 + 1e-9) + 1e-12;  // + floating-point slack
}

}  // namespace

ProfileCommandDecoder::ProfileCommandDecoder(const Profile& profile)
    : profile_(&profile), index_(profile.commands) {
  for (const auto& spec : profile.commands) {
    auto& fields = fields_.emplace_back();
    for (const auto& f : spec.fields) {
      const auto& signal = spec.message->signals[f.signal_index];
      Field field;
      if (f.constant) {
        bool saturated = false;
        field.constant_raw = vehicle::signal_value_to_raw(
            signal, f, vehicle::quantity_to_signal(f, *f.constant), saturated);
      } else {
        field.quantity = tx_quantity(static_cast<CommandQuantity>(f.quantity));
        field.tolerance = half_step(signal, f);
      }
      fields.push_back(field);
    }
  }
}

double ProfileCommandDecoder::tolerance(std::size_t message, std::size_t field) const {
  return fields_[message][field].tolerance;
}

std::optional<safety::DecodedCommand> ProfileCommandDecoder::decode(
    const dbc::CanFrame& frame) const {
  const auto found = index_.find(frame);
  if (!found) return std::nullopt;
  const auto& spec = profile_->commands[*found];
  const auto& m = *spec.message;
  if (frame.len != m.length) return std::nullopt;
  safety::DecodedCommand decoded;
  decoded.intact = spec.checksum_scheme.empty() || dbc::verify_checksum(m, frame);
  const auto& fields = fields_[*found];
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const FieldSpec& spec_field = spec.fields[i];
    const Field& field = fields[i];
    if (field.constant_raw) {
      const auto& signal = m.signals[spec_field.signal_index];
      const auto raw = dbc::extract_raw(m, spec_field.signal_index, frame.payload()) & mask(signal);
      decoded.intact = decoded.intact && raw == *field.constant_raw;
      continue;
    }
    // The loader bounds a message's fields to kMaxTxValues, so this always fits.
    decoded.values.push_back(
        {field.quantity, vehicle::read_field(m, spec_field, frame), field.tolerance});
  }
  return decoded;
}

}  // namespace zeus::vehicle_adapter
