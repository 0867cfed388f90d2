// Counter/checksum hooks and the built-in checksum schemes.
#include "zeus/dbc/integrity.hpp"

#include <algorithm>
#include <array>

#include "bits.hpp"
#include "integrity_plan.hpp"

namespace zeus::dbc {
namespace {

constexpr std::size_t kMaxSchemes = 64;

// Bytes holding only checksum bits are left out of the byte-wise schemes (the usual
// "CRC over the data bytes" convention); a partially shared byte is included with the
// checksum bits cleared.
template <class Fold>
std::uint8_t fold_bytes_outside_checksum(const ChecksumInput& in, std::uint8_t init, Fold fold) {
  const SignalPlan& cp =
      in.message.plan()
          .signals[static_cast<std::size_t>(in.message.plan().integrity.checksum_signal)];
  std::array<std::uint8_t, detail::kPaddedBytes> coverage{};
  if (cp.needed_bytes <= 64) detail::insert_field(cp, coverage.data(), ~std::uint64_t{0});
  std::uint8_t acc = init;
  for (std::size_t i = 0; i < in.payload.size(); ++i) {
    if (coverage[i] == 0xFF) continue;
    acc = fold(acc, in.payload[i]);
  }
  return acc;
}

std::uint64_t scheme_xor8(const ChecksumInput& in) {
  return fold_bytes_outside_checksum(
      in, 0, [](std::uint8_t a, std::uint8_t b) { return static_cast<std::uint8_t>(a ^ b); });
}

std::uint8_t crc8_j1850_step(std::uint8_t crc, std::uint8_t byte) {
  crc = static_cast<std::uint8_t>(crc ^ byte);
  for (int bit = 0; bit < 8; ++bit) {
    crc = (crc & 0x80U) != 0 ? static_cast<std::uint8_t>((crc << 1) ^ 0x1DU)
                             : static_cast<std::uint8_t>(crc << 1);
  }
  return crc;
}

std::uint64_t scheme_crc8_j1850(const ChecksumInput& in) {
  return static_cast<std::uint8_t>(fold_bytes_outside_checksum(in, 0xFF, crc8_j1850_step) ^ 0xFF);
}

std::uint8_t byte_at(const ChecksumInput& in, std::size_t i) {
  return i < in.payload.size() ? in.payload[i] : 0;
}

// GM ASCMLKASteeringCmd: the checksum makes (active << 11 | command & 0x7FF) + counter +
// checksum == 0 modulo 2^12. Those 12 bits are byte 0's low nibble and byte 1.
std::uint64_t scheme_gm_lkas(const ChecksumInput& in) {
  const std::uint64_t word = ((std::uint64_t{byte_at(in, 0)} & 0x0FU) << 8) | byte_at(in, 1);
  return (0x1000U - word - in.counter) & 0xFFFU;
}

// GM ASCMGasRegenCmd: 25-bit field, bytes 5..7 = ~b1, ~b2, (-b3 - counter), bit 24 zero.
std::uint64_t scheme_gm_gas_regen(const ChecksumInput& in) {
  const std::uint64_t hi = (0xFFU - byte_at(in, 1)) & 0xFFU;
  const std::uint64_t mid = (0xFFU - byte_at(in, 2)) & 0xFFU;
  const std::uint64_t lo = (0x100U - byte_at(in, 3) - in.counter) & 0xFFU;
  return (hi << 16) | (mid << 8) | lo;
}

// GM EBCMFrictionBrakeCmd: (mode << 12 | 12-bit command) + counter + checksum == 0 mod 2^16;
// mode and command are bytes 0 and 1.
std::uint64_t scheme_gm_friction_brake(const ChecksumInput& in) {
  const std::uint64_t word = (std::uint64_t{byte_at(in, 0)} << 8) | byte_at(in, 1);
  return (0x10000U - word - in.counter) & 0xFFFFU;
}

const SignalPlan* plan_of(const Message& m, std::int32_t index) {
  if (index < 0) return nullptr;
  return &m.plan().signals[static_cast<std::size_t>(index)];
}

bool payload_fits(const Message& m, std::span<const std::uint8_t> payload, std::int32_t index) {
  const SignalPlan* p = plan_of(m, index);
  return p != nullptr && p->needed_bytes <= payload.size();
}

std::uint64_t read_counter(const Message& m, const std::uint8_t* padded) {
  const SignalPlan* p = plan_of(m, m.plan().integrity.counter_signal);
  return p == nullptr ? 0 : detail::extract_field(*p, padded);
}

// CanFrame::len is a plain byte: never let a corrupt length widen the payload view.
std::span<const std::uint8_t> view(const CanFrame& f) {
  return {f.data.data(), std::min<std::size_t>(f.len, CanFrame::kMaxFdLen)};
}
std::span<std::uint8_t> view(CanFrame& f) {
  return {f.data.data(), std::min<std::size_t>(f.len, CanFrame::kMaxFdLen)};
}

}  // namespace

ChecksumRegistry::ChecksumRegistry() {
  schemes_.reserve(kMaxSchemes);
  schemes_.push_back({"xor8", scheme_xor8, 8});
  schemes_.push_back({"crc8_j1850", scheme_crc8_j1850, 8});
  schemes_.push_back({"gm_lkas_steer_12bit", scheme_gm_lkas, 12});
  schemes_.push_back({"gm_gas_regen", scheme_gm_gas_regen, 24});
  schemes_.push_back({"gm_friction_brake", scheme_gm_friction_brake, 16});
}

ChecksumRegistry& ChecksumRegistry::instance() {
  static ChecksumRegistry registry;
  return registry;
}

const ChecksumScheme* ChecksumRegistry::find(std::string_view scheme_name) const {
  for (const ChecksumScheme& s : schemes_) {
    if (s.name == scheme_name) return &s;
  }
  return nullptr;
}

bool ChecksumRegistry::add(std::string scheme_name, ChecksumFunction compute,
                           std::uint32_t min_bits) {
  if (compute == nullptr || find(scheme_name) != nullptr || schemes_.size() >= kMaxSchemes) {
    return false;
  }
  schemes_.push_back({std::move(scheme_name), compute, min_bits});
  return true;
}

std::vector<std::string> ChecksumRegistry::names() const {
  std::vector<std::string> out;
  for (const ChecksumScheme& s : schemes_) out.push_back(s.name);
  return out;
}

std::uint8_t xor8(std::span<const std::uint8_t> bytes) noexcept {
  std::uint8_t acc = 0;
  for (std::uint8_t b : bytes) acc = static_cast<std::uint8_t>(acc ^ b);
  return acc;
}

std::uint8_t crc8_j1850(std::span<const std::uint8_t> bytes) noexcept {
  std::uint8_t crc = 0xFF;
  for (std::uint8_t b : bytes) crc = crc8_j1850_step(crc, b);
  return static_cast<std::uint8_t>(crc ^ 0xFF);
}

namespace detail {

std::string resolve_integrity(const Message& m, const IntegritySpec& spec, IntegrityPlan& plan) {
  plan = {};
  const std::string where = "message '" + m.name + "'";
  if (!spec.checksum_scheme.empty()) {
    const ChecksumScheme* scheme = ChecksumRegistry::instance().find(spec.checksum_scheme);
    if (scheme == nullptr)
      return where + ": unknown checksum scheme '" + spec.checksum_scheme + "'";
    const auto index = m.signal_index(spec.checksum_signal);
    if (!index) return where + ": no checksum signal '" + spec.checksum_signal + "'";
    const Signal& s = m.signals[*index];
    if (s.length < scheme->min_bits) {
      return where + ": checksum signal '" + s.name + "' has " + std::to_string(s.length) +
             " bits, scheme '" + scheme->name + "' needs " + std::to_string(scheme->min_bits);
    }
    plan.scheme = scheme;
    plan.checksum_signal = static_cast<std::int32_t>(*index);
  } else if (!spec.checksum_signal.empty()) {
    return where + ": checksum signal '" + spec.checksum_signal + "' given without a scheme";
  }
  if (!spec.counter_signal.empty()) {
    const auto index = m.signal_index(spec.counter_signal);
    if (!index) return where + ": no counter signal '" + spec.counter_signal + "'";
    const Signal& s = m.signals[*index];
    const std::uint64_t full = s.length >= 64 ? 0 : (std::uint64_t{1} << s.length);
    plan.counter_modulus = spec.counter_modulus.value_or(full);
    if (plan.counter_modulus == 0 || (full != 0 && plan.counter_modulus > full)) {
      return where + ": counter modulus " + std::to_string(plan.counter_modulus) +
             " does not fit counter signal '" + s.name + "' (" + std::to_string(s.length) +
             " bits)";
    }
    plan.counter_signal = static_cast<std::int32_t>(*index);
  }
  return {};
}

}  // namespace detail

bool has_checksum(const Message& message) {
  return message.plan().integrity.scheme != nullptr;
}

bool has_counter(const Message& message) {
  return message.plan().integrity.counter_signal >= 0;
}

std::optional<std::uint64_t> compute_checksum(const Message& message,
                                              std::span<const std::uint8_t> payload) {
  const IntegrityPlan& ip = message.plan().integrity;
  if (ip.scheme == nullptr || !payload_fits(message, payload, ip.checksum_signal)) {
    return std::nullopt;
  }
  std::array<std::uint8_t, detail::kPaddedBytes> buf;
  detail::copy_padded(payload, buf.data());
  const SignalPlan& cp = *plan_of(message, ip.checksum_signal);
  detail::insert_field(cp, buf.data(), 0);
  const std::size_t n = payload.size() < 64 ? payload.size() : 64;
  const ChecksumInput input{message, std::span<const std::uint8_t>(buf.data(), n),
                            read_counter(message, buf.data()),
                            message.signals[static_cast<std::size_t>(ip.checksum_signal)]};
  return ip.scheme->compute(input) & cp.mask;
}

Result<void> apply_checksum(const Message& message, std::span<std::uint8_t> payload) {
  const IntegrityPlan& ip = message.plan().integrity;
  if (ip.scheme == nullptr) {
    return Error{"message '" + message.name + "' has no checksum configured"};
  }
  const auto value = compute_checksum(message, payload);
  if (!value) {
    return Error{"message '" + message.name + "': payload of " + std::to_string(payload.size()) +
                 " bytes is too short for its checksum"};
  }
  std::array<std::uint8_t, detail::kPaddedBytes> buf;
  detail::copy_padded(payload, buf.data());
  detail::insert_field(*plan_of(message, ip.checksum_signal), buf.data(), *value);
  std::copy_n(buf.begin(), payload.size() < 64 ? payload.size() : 64, payload.begin());
  return {};
}

Result<void> apply_checksum(const Message& message, CanFrame& frame) {
  return apply_checksum(message, view(frame));
}

bool verify_checksum(const Message& message, std::span<const std::uint8_t> payload) {
  const auto expected = compute_checksum(message, payload);
  if (!expected) return false;
  std::array<std::uint8_t, detail::kPaddedBytes> buf;
  detail::copy_padded(payload, buf.data());
  const SignalPlan& cp = *plan_of(message, message.plan().integrity.checksum_signal);
  return detail::extract_field(cp, buf.data()) == *expected;
}

bool verify_checksum(const Message& message, const CanFrame& frame) {
  return verify_checksum(message, view(frame));
}

std::optional<std::uint64_t> counter_value(const Message& message,
                                           std::span<const std::uint8_t> payload) {
  const std::int32_t index = message.plan().integrity.counter_signal;
  if (!payload_fits(message, payload, index)) return std::nullopt;
  std::array<std::uint8_t, detail::kPaddedBytes> buf;
  detail::copy_padded(payload, buf.data());
  return detail::extract_field(*plan_of(message, index), buf.data());
}

std::optional<std::uint64_t> counter_value(const Message& message, const CanFrame& frame) {
  return counter_value(message, view(frame));
}

Result<void> set_counter(const Message& message, CanFrame& frame, std::uint64_t counter) {
  const IntegrityPlan& ip = message.plan().integrity;
  if (ip.counter_signal < 0) {
    return Error{"message '" + message.name + "' has no counter configured"};
  }
  if (!payload_fits(message, view(frame), ip.counter_signal)) {
    return Error{"message '" + message.name + "': frame of " + std::to_string(frame.len) +
                 " bytes is too short for its counter"};
  }
  std::array<std::uint8_t, detail::kPaddedBytes> buf;
  detail::copy_padded(view(frame), buf.data());
  detail::insert_field(*plan_of(message, ip.counter_signal), buf.data(),
                       counter % ip.counter_modulus);
  std::copy_n(buf.begin(), std::min<std::size_t>(frame.len, CanFrame::kMaxFdLen),
              frame.data.begin());
  return {};
}

std::uint64_t next_counter(const Message& message, std::uint64_t counter) {
  const IntegrityPlan& ip = message.plan().integrity;
  if (ip.counter_signal < 0) return 0;
  return (counter + 1) % ip.counter_modulus;
}

bool counter_follows(const Message& message, std::uint64_t previous, std::uint64_t current) {
  return has_counter(message) && next_counter(message, previous) == current;
}

Result<void> apply_integrity(const Message& message, CanFrame& frame, std::uint64_t counter) {
  if (has_counter(message)) {
    if (auto r = set_counter(message, frame, counter); !r) return r;
  }
  if (has_checksum(message)) return apply_checksum(message, frame);
  if (!has_counter(message)) {
    return Error{"message '" + message.name + "' has no counter or checksum configured"};
  }
  return {};
}

}  // namespace zeus::dbc
