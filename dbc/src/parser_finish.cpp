// Post-pass of the parser: multiplexor resolution, attribute semantics, validation.
#include <algorithm>
#include <array>
#include <cmath>

#include "overlap_check.hpp"
#include "parser_state.hpp"
#include "zeus/dbc/can_frame.hpp"

namespace zeus::dbc::detail {
namespace {

std::optional<double> numeric(const AttributeValue& v) {
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  if (const auto* d = std::get_if<double>(&v)) return *d;
  return std::nullopt;
}

const AttributeDefinition* find_def(const Database& db, std::string_view name, ObjectKind k) {
  return db.find_attribute_definition(name, k);
}

// The enum name an attribute value stands for (ENUM values are written as indexes).
std::optional<std::string> enum_name(const AttributeDefinition* def, const AttributeValue& v) {
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  if (def == nullptr) return std::nullopt;
  const auto index = numeric(v);
  if (!index || *index < 0 || *index >= static_cast<double>(def->enum_values.size())) {
    return std::nullopt;
  }
  return def->enum_values[static_cast<std::size_t>(*index)];
}

// A value parsed before its BA_DEF_ was read as an integer for want of a type; give every value
// of a FLOAT attribute a double now, as a file with its definitions first would have, so the
// model does not depend on statement order (and the writer's output reads back equal).
void type_values_by_definition(Database& db) {
  const auto fix = [&](const std::string& name, bool relation, AttributeValue& v) {
    const auto* integer = std::get_if<std::int64_t>(&v);
    if (integer == nullptr) return;
    for (const AttributeDefinition& d : db.attribute_definitions) {
      if (d.name != name || is_relation(d.object) != relation) continue;
      if (d.type == AttributeType::kFloat) v = static_cast<double>(*integer);
      return;  // the first match, as the parser's lookup
    }
  };
  const auto fix_all = [&](std::vector<Attribute>& attributes) {
    for (Attribute& a : attributes) fix(a.name, false, a.value);
  };
  fix_all(db.attributes);
  for (Node& n : db.nodes) fix_all(n.attributes);
  for (Message& m : db.messages) {
    fix_all(m.attributes);
    for (Signal& sig : m.signals) fix_all(sig.attributes);
  }
  for (EnvironmentVariable& e : db.env_vars) fix_all(e.attributes);
  for (RelationAttribute& r : db.relation_attributes) fix(r.name, true, r.value);
}

void apply_message_attributes(ParseState& st, Message& m, const MessageSource& src) {
  const Database& db = st.db;
  if (const Attribute* a = m.find_attribute("GenMsgCycleTime")) {
    const auto v = numeric(a->value);
    if (v && *v >= 0 && *v <= 4.0e9) {
      m.cycle_time_ms = static_cast<std::uint32_t>(std::llround(*v));
    } else {
      st.report(src.at, "message '" + m.name + "': GenMsgCycleTime is not a valid time", false);
    }
  }
  const AttributeDefinition* ff = find_def(db, "VFrameFormat", ObjectKind::kMessage);
  std::optional<std::string> format;
  if (const Attribute* a = m.find_attribute("VFrameFormat")) {
    format = enum_name(ff, a->value);
  } else if (ff != nullptr && ff->default_value) {
    format = enum_name(ff, *ff->default_value);
  }
  if (format) m.fd = format->find("FD") != std::string::npos;
  for (std::size_t i = 0; i < m.signals.size(); ++i) {
    Signal& s = m.signals[i];
    if (const Attribute* a = s.find_attribute("GenSigStartValue")) {
      const auto v = numeric(a->value);
      if (v && std::fabs(*v) < 9.2e18) {
        s.initial_raw = std::llround(*v);
      } else {
        st.report(src.signals[i].at, "signal '" + s.name + "': GenSigStartValue is not a number",
                  false);
      }
    }
  }
}

// `mN` means "selected when the message's multiplexor (M) has raw value N". With several
// multiplexors, only SG_MUL_VAL_ says which; without it the first one is taken (warning).
void resolve_simple_mux(ParseState& st, Message& m, const MessageSource& src) {
  std::vector<std::size_t> multiplexors;
  for (std::size_t i = 0; i < m.signals.size(); ++i) {
    if (m.signals[i].is_multiplexor) multiplexors.push_back(i);
  }
  for (std::size_t i = 0; i < m.signals.size(); ++i) {
    Signal& s = m.signals[i];
    const auto& value = src.signals[i].simple_mux_value;
    if (!value || (s.mux && s.mux->extended)) continue;
    if (multiplexors.empty() || (multiplexors.size() == 1 && multiplexors[0] == i)) {
      st.report(src.signals[i].at,
                "signal '" + s.name + "' in message '" + m.name + "' is multiplexed (m" +
                    std::to_string(*value) + ") but the message has no multiplexor (M)",
                true);
      continue;
    }
    std::size_t chosen = multiplexors[0] == i ? multiplexors[1] : multiplexors[0];
    const std::size_t others = multiplexors.size() - (s.is_multiplexor ? 1 : 0);
    if (others > 1) {
      st.report(src.signals[i].at,
                "signal '" + s.name + "': message '" + m.name +
                    "' has several multiplexors and no SG_MUL_VAL_ for it; "
                    "using '" +
                    m.signals[chosen].name + "'",
                false);
    }
    s.mux = MuxSelector{m.signals[chosen].name, {{*value, *value}}, false};
  }
  for (std::size_t i = 0; i < m.signals.size(); ++i) {
    const Signal& s = m.signals[i];
    if (s.mux && s.mux->extended) {
      const Signal* parent = m.find_signal(s.mux->multiplexor);
      if (parent == nullptr || !parent->is_multiplexor) {
        st.report(src.signals[i].at,
                  "signal '" + s.name + "' in message '" + m.name + "': SG_MUL_VAL_ multiplexor '" +
                      s.mux->multiplexor + "' is not a multiplexor signal of the message",
                  true);
      }
    }
  }
}

// Calls on_bit(bit) for each bit a signal occupies, in little-endian linear numbering of the
// payload, from its start bit on; false when some bit falls outside `payload_bits`.
template <class OnBit>
bool for_each_bit(const Signal& s, std::size_t payload_bits, OnBit&& on_bit) {
  if (s.length < 1 || s.length > 64) return false;
  if (s.byte_order == ByteOrder::kLittleEndian) {
    if (std::uint64_t{s.start_bit} + s.length > payload_bits) return false;
    for (std::uint32_t k = 0; k < s.length; ++k) on_bit(std::uint64_t{s.start_bit} + k);
    return true;
  }
  // Big endian: walk from the MSB down through the sawtooth numbering.
  std::int64_t bit = s.start_bit;
  for (std::uint32_t k = 0; k < s.length; ++k) {
    if (bit < 0 || bit >= static_cast<std::int64_t>(payload_bits)) return false;
    on_bit(static_cast<std::uint64_t>(bit));
    bit = (bit % 8 == 0) ? bit + 15 : bit - 1;
  }
  return true;
}

// One bit per payload bit of the largest (64-byte) frame: signals sharing none cannot overlap.
using PayloadMask = std::array<std::uint64_t, CanFrame::kMaxFdLen / 8>;

void validate_message(ParseState& st, const Message& m, const MessageSource& src) {
  // CANdb++'s holder of signals attached to no message: not a frame, nothing to check.
  if (m.name == "VECTOR__INDEPENDENT_SIG_MSG") return;
  if (m.length > CanFrame::kMaxFdLen) {
    st.report(
        src.at,
        "message '" + m.name + "' has length " + std::to_string(m.length) + ", more than 64 bytes",
        true);
  }
  const std::size_t payload_bits = std::min<std::size_t>(std::size_t{m.length} * 8, 512);
  PayloadMask used{};
  bool shared = false;  // some bit is in two signals: the exact check below decides
  for (std::size_t i = 0; i < m.signals.size(); ++i) {
    const Signal& s = m.signals[i];
    const Position at = src.signals[i].at;
    if (s.length < 1 || s.length > 64) {
      st.report(
          at, "signal '" + s.name + "' has length " + std::to_string(s.length) + ", expected 1..64",
          true);
      continue;
    }
    if ((s.value_type == ValueType::kFloat32 && s.length != 32) ||
        (s.value_type == ValueType::kFloat64 && s.length != 64)) {
      st.report(at,
                "signal '" + s.name + "' is " +
                    (s.value_type == ValueType::kFloat32 ? "float (needs 32 bits)"
                                                         : "double (needs 64 bits)") +
                    " but has " + std::to_string(s.length) + " bits",
                true);
    }
    if (s.factor == 0.0) {
      st.report(at, "signal '" + s.name + "' has factor 0; it cannot be encoded", false);
    }
    PayloadMask mine{};
    const auto mark = [&mine](std::uint64_t bit) {
      mine[bit / 64] |= std::uint64_t{1} << (bit % 64);
    };
    if (!for_each_bit(s, payload_bits, mark)) {
      st.report(at,
                "signal '" + s.name + "' (start bit " + std::to_string(s.start_bit) + ", length " +
                    std::to_string(s.length) + ", " +
                    (s.byte_order == ByteOrder::kBigEndian ? "big" : "little") +
                    " endian) does not fit in message '" + m.name + "' of " +
                    std::to_string(m.length) + " bytes",
                true);
      continue;
    }
    for (std::size_t w = 0; w < used.size(); ++w) {
      shared = shared || (used[w] & mine[w]) != 0;
      used[w] |= mine[w];
    }
  }
  // Most messages share no bit at all; only those that do pay for the multiplexing-aware check.
  if (!shared) return;
  std::vector<std::vector<std::uint16_t>> bits(m.signals.size());
  for (std::size_t i = 0; i < m.signals.size(); ++i) {
    auto& placed = bits[i];
    const auto add = [&placed](std::uint64_t bit) {
      placed.push_back(static_cast<std::uint16_t>(bit));
    };
    if (!for_each_bit(m.signals[i], payload_bits, add)) placed.clear();  // reported above
  }
  check_overlaps(m, bits, [&](std::size_t j, std::string text) {
    st.report(src.signals[j].at, std::move(text), true);
  });
}

}  // namespace

void finish_and_validate(ParseState& st) {
  type_values_by_definition(st.db);
  std::unordered_map<std::string, std::size_t> names;
  for (std::size_t k = 0; k < st.db.messages.size(); ++k) {
    Message& m = st.db.messages[k];
    const MessageSource& src = st.sources[k];
    if (!names.emplace(m.name, k).second) {
      st.report(src.at, "duplicate message name '" + m.name + "'", true);
    }
    resolve_simple_mux(st, m, src);
    apply_message_attributes(st, m, src);
    validate_message(st, m, src);
  }
}

}  // namespace zeus::dbc::detail
