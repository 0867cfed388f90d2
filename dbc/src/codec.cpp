// Plan-driven decode (the hot path) and checked encode.
#include "zeus/dbc/codec.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <string>

#include "bits.hpp"
#include "plan_kind.hpp"
#include "zeus/dbc/integrity.hpp"

namespace zeus::dbc {
namespace {

double to_double(const SignalPlan& p, std::uint64_t raw) noexcept {
  switch (p.kind) {
    case PlanKind::kUnsigned:
      return static_cast<double>(raw);
    case PlanKind::kSigned:
      return static_cast<double>(static_cast<std::int64_t>(raw));
    case PlanKind::kFloat32:
      return static_cast<double>(std::bit_cast<float>(static_cast<std::uint32_t>(raw)));
    case PlanKind::kFloat64:
      return std::bit_cast<double>(raw);
  }
  return 0.0;
}

inline DecodedSignal decode_one(const SignalPlan& p, const std::uint8_t* buf) noexcept {
  std::uint64_t raw = detail::extract_field(p, buf);
  raw = (raw ^ p.sign_bit) - p.sign_bit;  // sign-extends signed fields, no-op otherwise
  const double value =
      p.plain_integer ? static_cast<double>(static_cast<std::int64_t>(raw)) : to_double(p, raw);
  return {raw, value * p.factor + p.offset, true};
}

bool selected(const MessagePlan& plan, const SignalPlan& p, const DecodedSignal& parent) noexcept {
  if (!parent.present) return false;
  for (std::uint32_t r = p.mux_range_begin; r < p.mux_range_end; ++r) {
    if (parent.raw_bits >= plan.mux_ranges[r].low && parent.raw_bits <= plan.mux_ranges[r].high) {
      return true;
    }
  }
  return false;
}

std::string format_number(double v) {
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : std::string("?");
}

std::string where(const Signal& s) {
  return "signal '" + s.name + "'";
}

}  // namespace

std::size_t decode(const Message& message, std::span<const std::uint8_t> payload,
                   std::span<DecodedSignal> out) noexcept {
  const MessagePlan& plan = message.plan();
  const std::size_t n = plan.signals.size() < out.size() ? plan.signals.size() : out.size();
  alignas(8) std::uint8_t buf[detail::kPaddedBytes];
  const std::size_t len = payload.size();
  // Zero only what the windows can read: three words cover any classic frame.
  if (plan.window_bytes <= 24 && len <= 8) {
    std::memset(buf, 0, 24);
    if (len == 8) {
      std::memcpy(buf, payload.data(), 8);
    } else if (len != 0) {
      std::memcpy(buf, payload.data(), len);
    }
  } else {
    detail::copy_padded(payload, buf);
  }
  std::size_t present = 0;
  if (!plan.multiplexed) {
    for (std::size_t i = 0; i < n; ++i) {
      const SignalPlan& p = plan.signals[i];
      if (p.needed_bytes > len) {
        out[i] = {};
        continue;
      }
      out[i] = decode_one(p, buf);
      ++present;
    }
    return present;
  }
  for (const std::uint32_t i : plan.order) {
    if (i >= n) continue;
    const SignalPlan& p = plan.signals[i];
    if (p.needed_bytes > len ||
        (p.mux_parent >= 0 && (static_cast<std::size_t>(p.mux_parent) >= n ||
                               !selected(plan, p, out[static_cast<std::size_t>(p.mux_parent)])))) {
      out[i] = {};
      continue;
    }
    out[i] = decode_one(p, buf);
    ++present;
  }
  return present;
}

std::vector<DecodedSignal> decode(const Message& message, std::span<const std::uint8_t> payload) {
  std::vector<DecodedSignal> out(message.signals.size());
  decode(message, payload, out);
  return out;
}

std::uint64_t extract_raw(const Message& message, std::size_t signal_index,
                          std::span<const std::uint8_t> payload) noexcept {
  if (signal_index >= message.plan().signals.size()) return 0;
  const SignalPlan& p = message.plan().signals[signal_index];
  if (p.needed_bytes > payload.size()) return 0;
  alignas(8) std::uint8_t buf[detail::kPaddedBytes];
  detail::copy_padded(payload, buf);
  return decode_one(p, buf).raw_bits;
}

double raw_to_physical(const Signal& signal, std::uint64_t raw_bits) noexcept {
  SignalPlan p;
  p.kind = detail::plan_kind(signal);
  return to_double(p, raw_bits) * signal.factor + signal.offset;
}

void insert_raw(const Message& message, std::size_t signal_index, std::uint64_t raw_bits,
                std::span<std::uint8_t> payload) noexcept {
  if (signal_index >= message.plan().signals.size()) return;
  const SignalPlan& p = message.plan().signals[signal_index];
  if (p.needed_bytes > payload.size()) return;
  alignas(8) std::uint8_t buf[detail::kPaddedBytes];
  detail::copy_padded(payload, buf);
  detail::insert_field(p, buf, raw_bits);
  const std::size_t n = payload.size() < 64 ? payload.size() : 64;
  std::copy_n(buf, n, payload.begin());
}

Result<std::uint64_t> physical_to_raw(const Signal& signal, double physical, bool check_range) {
  if (!std::isfinite(physical)) {
    return Error{where(signal) + ": value " + format_number(physical) + " is not finite"};
  }
  if (check_range && signal.has_range()) {
    // A relative slack of 1e-12 absorbs decimal rounding in the file's [min|max].
    const double slack = 1e-12 * std::max(std::fabs(signal.minimum), std::fabs(signal.maximum));
    if (physical < signal.minimum - slack || physical > signal.maximum + slack) {
      return Error{where(signal) + ": value " + format_number(physical) + " outside range [" +
                   format_number(signal.minimum) + ", " + format_number(signal.maximum) + "]"};
    }
  }
  const double scaled = (physical - signal.offset) / signal.factor;
  if (!std::isfinite(scaled)) {
    return Error{where(signal) + ": value " + format_number(physical) +
                 " cannot be scaled by factor " + format_number(signal.factor)};
  }
  const std::uint32_t len = signal.length;
  const std::uint64_t mask = len >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << len) - 1;
  if (signal.value_type == ValueType::kFloat32) {
    return std::uint64_t{std::bit_cast<std::uint32_t>(static_cast<float>(scaled))};
  }
  if (signal.value_type == ValueType::kFloat64) return std::bit_cast<std::uint64_t>(scaled);
  const double rounded = std::nearbyint(scaled);
  if (signal.is_signed) {
    const double limit = std::ldexp(1.0, static_cast<int>(len) - 1);
    if (rounded < -limit || rounded >= limit) {
      return Error{where(signal) + ": value " + format_number(physical) + " (raw " +
                   format_number(rounded) + ") does not fit " + std::to_string(len) +
                   "-bit signed raw range [" + format_number(-limit) + ", " +
                   format_number(limit - 1) + "]"};
    }
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(rounded)) & mask;
  }
  const double limit = std::ldexp(1.0, static_cast<int>(len));
  if (rounded < 0 || rounded >= limit) {
    return Error{where(signal) + ": value " + format_number(physical) + " (raw " +
                 format_number(rounded) + ") does not fit " + std::to_string(len) +
                 "-bit unsigned raw range [0, " + format_number(limit - 1) + "]"};
  }
  return static_cast<std::uint64_t>(rounded);
}

namespace {

Result<std::uint64_t> raw_for(const Signal& signal, const SignalAssignment& a, bool check_range) {
  const std::uint32_t len = signal.length;
  const std::uint64_t mask = len >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << len) - 1;
  if (const double* v = std::get_if<double>(&a.value)) {
    return physical_to_raw(signal, *v, check_range);
  }
  if (const auto* label = std::get_if<std::string_view>(&a.value)) {
    const auto value = signal.choice_value(*label);
    if (!value) {
      std::string known;
      for (const Choice& c : signal.choices) known += (known.empty() ? "" : ", ") + c.label;
      return Error{where(signal) + ": no choice '" + std::string(*label) +
                   "' (choices: " + (known.empty() ? "none" : known) + ")"};
    }
    return static_cast<std::uint64_t>(*value) & mask;
  }
  const std::uint64_t bits = std::get<RawValue>(a.value).bits;
  if ((bits & ~mask) == 0) return bits;
  if (signal.is_signed && signal.value_type == ValueType::kInteger) {
    const auto v = static_cast<std::int64_t>(bits);
    const std::int64_t lowest = len >= 64 ? INT64_MIN : -(std::int64_t{1} << (len - 1));
    if (v >= lowest && v < 0) return bits & mask;
  }
  return Error{where(signal) + ": raw value " + std::to_string(bits) + " does not fit " +
               std::to_string(len) + " bits"};
}

bool is_integrity_signal(const Message& m, std::size_t i) {
  const IntegrityPlan& ip = m.plan().integrity;
  return static_cast<std::int64_t>(i) == ip.checksum_signal ||
         static_cast<std::int64_t>(i) == ip.counter_signal;
}

}  // namespace

Result<void> encode(const Message& message, std::span<const SignalAssignment> assignments,
                    std::span<std::uint8_t> payload, const EncodeOptions& options) {
  const MessagePlan& plan = message.plan();
  const std::size_t n = message.signals.size();
  // A non-strictly loaded message may declare more than 64 bytes; frames never carry more.
  const std::size_t length = std::min<std::size_t>(message.length, CanFrame::kMaxFdLen);
  if (payload.size() < length) {
    return Error{"message '" + message.name + "': payload of " + std::to_string(payload.size()) +
                 " bytes, needs " + std::to_string(length)};
  }
  std::vector<std::uint64_t> raws(n, 0);
  std::vector<bool> assigned(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& init = message.signals[i].initial_raw;
    if (init) raws[i] = static_cast<std::uint64_t>(*init) & plan.signals[i].mask;
  }
  for (const SignalAssignment& a : assignments) {
    const auto index = message.signal_index(a.signal);
    if (!index) {
      return Error{"message '" + message.name + "' has no signal '" + std::string(a.signal) + "'"};
    }
    auto raw = raw_for(message.signals[*index], a, options.check_range);
    if (!raw) return Error{"message '" + message.name + "': " + raw.error_message()};
    raws[*index] = *raw;
    assigned[*index] = true;
  }
  // Which signals the multiplexor values select, in plan order (multiplexors first).
  std::vector<bool> present(n, false);
  for (const std::uint32_t i : plan.order) {
    const SignalPlan& p = plan.signals[i];
    if (p.needed_bytes > length) continue;
    if (p.mux_parent < 0) {
      present[i] = true;
      continue;
    }
    const auto parent = static_cast<std::size_t>(p.mux_parent);
    if (!present[parent]) continue;
    const std::uint64_t selector =
        (raws[parent] ^ plan.signals[parent].sign_bit) - plan.signals[parent].sign_bit;
    for (std::uint32_t r = p.mux_range_begin; r < p.mux_range_end; ++r) {
      if (selector >= plan.mux_ranges[r].low && selector <= plan.mux_ranges[r].high) {
        present[i] = true;
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Signal& s = message.signals[i];
    if (assigned[i] && !present[i]) {
      if (plan.signals[i].needed_bytes > length) {
        return Error{"message '" + message.name + "': " + where(s) + " does not fit in " +
                     std::to_string(length) + " bytes"};
      }
      if (options.strict) {
        return Error{"message '" + message.name + "': " + where(s) +
                     " is not selected by multiplexor '" + s.mux->multiplexor + "'"};
      }
    }
  }
  // Missing signals are reported after misplaced ones: a wrong multiplexor value explains both.
  for (std::size_t i = 0; i < n; ++i) {
    if (options.strict && present[i] && !assigned[i] &&
        !(options.apply_integrity && is_integrity_signal(message, i))) {
      return Error{"message '" + message.name + "': " + where(message.signals[i]) +
                   " is not assigned"};
    }
  }
  alignas(8) std::uint8_t buf[detail::kPaddedBytes];
  std::fill_n(buf, detail::kPaddedBytes, options.padding_ones ? 0xFF : 0x00);
  for (const std::uint32_t i : plan.order) {
    if (present[i]) detail::insert_field(plan.signals[i], buf, raws[i]);
  }
  std::copy_n(buf, length, payload.begin());
  std::fill(payload.begin() + static_cast<std::ptrdiff_t>(length), payload.end(), std::uint8_t{0});
  if (options.apply_integrity) {
    const auto used = payload.first(length);
    const IntegrityPlan& ip = plan.integrity;
    if (ip.counter_signal >= 0 && present[static_cast<std::size_t>(ip.counter_signal)]) {
      insert_raw(message, static_cast<std::size_t>(ip.counter_signal),
                 options.counter % ip.counter_modulus, used);
    }
    if (ip.scheme != nullptr && present[static_cast<std::size_t>(ip.checksum_signal)]) {
      if (auto r = apply_checksum(message, used); !r) return r;
    }
  }
  return {};
}

Result<CanFrame> encode_frame(const Message& message, std::span<const SignalAssignment> assignments,
                              const EncodeOptions& options) {
  CanFrame frame;
  frame.id = message.id;
  frame.extended = message.extended;
  frame.fd = message.fd || message.length > CanFrame::kMaxClassicLen;
  frame.len = static_cast<std::uint8_t>(message.length > 64 ? 64 : message.length);
  if (auto r = encode(message, assignments, frame.payload(), options); !r) return r.error();
  return frame;
}

}  // namespace zeus::dbc
