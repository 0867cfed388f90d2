// Model lookups and Database::finalize (indexes + decode plans).
#include "zeus/dbc/model.hpp"

#include <algorithm>

#include "integrity_plan.hpp"
#include "plan_kind.hpp"

namespace zeus::dbc {

PlanKind Signal::plan_kind() const noexcept {
  return detail::plan_kind(*this);
}

namespace {

constexpr std::uint16_t kNeverFits = 0xFFFF;

SignalPlan plan_signal(const Signal& s) {
  SignalPlan p;
  p.length = static_cast<std::uint8_t>(std::clamp<std::uint32_t>(s.length, 1, 64));
  p.mask = p.length == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << p.length) - 1;
  p.factor = s.factor;
  p.offset = s.offset;
  p.big_endian = s.byte_order == ByteOrder::kBigEndian;
  p.kind = s.plan_kind();
  if (p.kind == PlanKind::kSigned) p.sign_bit = std::uint64_t{1} << (p.length - 1);
  p.plain_integer = p.kind == PlanKind::kSigned || (p.kind == PlanKind::kUnsigned && p.length < 64);

  // Linear bit index of the field's first bit in its byte-order's numbering.
  std::uint64_t first = s.start_bit;
  if (p.big_endian) first = (std::uint64_t{s.start_bit} / 8) * 8 + (7 - s.start_bit % 8);
  const std::uint64_t last = first + p.length - 1;
  const std::uint64_t needed = last / 8 + 1;
  if (s.length < 1 || s.length > 64 || needed > 64) {
    p.needed_bytes = kNeverFits;
    return p;
  }
  p.byte_offset = static_cast<std::uint16_t>(first / 8);
  p.bit_shift = static_cast<std::uint8_t>(first % 8);
  p.spills = p.bit_shift + p.length > 64;
  p.needed_bytes = static_cast<std::uint16_t>(needed);
  if (!p.spills) {
    p.right_shift =
        static_cast<std::uint8_t>(p.big_endian ? 64 - p.bit_shift - p.length : p.bit_shift);
  }
  return p;
}

// Decode order with every multiplexor before the signals it selects; signals whose
// multiplexor is missing or part of a cycle never become present.
void order_signals(const Message& m, MessagePlan& plan) {
  const std::size_t n = m.signals.size();
  std::vector<int> state(n, 0);  // 0 new, 1 visiting, 2 done
  plan.order.clear();
  plan.order.reserve(n);
  for (std::size_t root = 0; root < n; ++root) {
    // Walk up the parent chain iteratively, then emit from the top down.
    std::vector<std::size_t> chain;
    std::size_t cur = root;
    bool cyclic = false;
    while (state[cur] == 0) {
      state[cur] = 1;
      chain.push_back(cur);
      const std::int32_t parent = plan.signals[cur].mux_parent;
      if (parent < 0) break;
      cur = static_cast<std::size_t>(parent);
      if (state[cur] == 1) cyclic = true;
    }
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      if (cyclic) plan.signals[*it].needed_bytes = kNeverFits;
      state[*it] = 2;
      plan.order.push_back(static_cast<std::uint32_t>(*it));
    }
  }
}

MessagePlan plan_message(const Message& m) {
  MessagePlan plan;
  plan.signals.reserve(m.signals.size());
  for (const Signal& s : m.signals) plan.signals.push_back(plan_signal(s));
  for (std::size_t i = 0; i < m.signals.size(); ++i) {
    const Signal& s = m.signals[i];
    if (!s.mux) continue;
    plan.multiplexed = true;
    SignalPlan& p = plan.signals[i];
    const auto parent = m.signal_index(s.mux->multiplexor);
    if (!parent || *parent == i) {
      p.needed_bytes = kNeverFits;
      continue;
    }
    p.mux_parent = static_cast<std::int32_t>(*parent);
    p.mux_range_begin = static_cast<std::uint32_t>(plan.mux_ranges.size());
    for (const MuxRange& r : s.mux->ranges) plan.mux_ranges.push_back({r.low, r.high});
    p.mux_range_end = static_cast<std::uint32_t>(plan.mux_ranges.size());
  }
  for (const SignalPlan& p : plan.signals) {
    if (p.needed_bytes > 64) continue;
    const auto end = static_cast<std::uint16_t>(p.byte_offset + 9);
    if (end > plan.window_bytes) plan.window_bytes = end;
  }
  if (plan.multiplexed) {
    order_signals(m, plan);
  } else {
    plan.order.resize(m.signals.size());
    for (std::size_t i = 0; i < plan.order.size(); ++i) {
      plan.order[i] = static_cast<std::uint32_t>(i);
    }
  }
  return plan;
}

const Attribute* find_in(const std::vector<Attribute>& attrs, std::string_view name) {
  for (const Attribute& a : attrs) {
    if (a.name == name) return &a;
  }
  return nullptr;
}

const std::string* string_attribute(const Message& m, std::string_view name) {
  const Attribute* a = m.find_attribute(name);
  if (a == nullptr) return nullptr;
  return std::get_if<std::string>(&a->value);
}

// Data-driven hooks from the DBC itself: BA_ "ZeusChecksum" BO_ <id> "crc8_j1850"; etc.
std::optional<IntegritySpec> integrity_from_attributes(const Message& m) {
  const std::string* scheme = string_attribute(m, "ZeusChecksum");
  const std::string* checksum = string_attribute(m, "ZeusChecksumSignal");
  const std::string* counter = string_attribute(m, "ZeusCounterSignal");
  if (scheme == nullptr && counter == nullptr) return std::nullopt;
  IntegritySpec spec;
  if (scheme != nullptr) spec.checksum_scheme = *scheme;
  if (checksum != nullptr) spec.checksum_signal = *checksum;
  if (counter != nullptr) spec.counter_signal = *counter;
  return spec;
}

}  // namespace

std::string_view Signal::choice_label(std::uint64_t raw_bits) const {
  const auto value = static_cast<std::int64_t>(raw_bits);
  auto it = std::lower_bound(choices.begin(), choices.end(), value,
                             [](const Choice& c, std::int64_t v) { return c.value < v; });
  if (it != choices.end() && it->value == value) return it->label;
  return {};
}

std::optional<std::int64_t> Signal::choice_value(std::string_view label) const {
  for (const Choice& c : choices) {
    if (c.label == label) return c.value;
  }
  return std::nullopt;
}

const Attribute* Signal::find_attribute(std::string_view attr) const {
  return find_in(attributes, attr);
}

const Signal* Message::find_signal(std::string_view signal_name) const {
  const auto i = signal_index(signal_name);
  return i ? &signals[*i] : nullptr;
}

std::optional<std::size_t> Message::signal_index(std::string_view signal_name) const {
  for (std::size_t i = 0; i < signals.size(); ++i) {
    if (signals[i].name == signal_name) return i;
  }
  return std::nullopt;
}

const Attribute* Message::find_attribute(std::string_view attr) const {
  return find_in(attributes, attr);
}

void Database::finalize() {
  by_id_.clear();
  by_name_.clear();
  for (std::size_t i = 0; i < messages.size(); ++i) {
    Message& m = messages[i];
    by_id_.emplace(m.dbc_id(), i);  // first definition wins, as in cantools
    by_name_.emplace(m.name, i);
    for (Signal& s : m.signals) {
      std::sort(s.choices.begin(), s.choices.end(),
                [](const Choice& a, const Choice& b) { return a.value < b.value; });
    }
    m.plan_ = plan_message(m);
    if (!m.integrity) m.integrity = integrity_from_attributes(m);
    if (m.integrity) (void)detail::resolve_integrity(m, *m.integrity, m.plan_.integrity);
  }
}

Result<void> Database::configure_integrity(std::string_view message_name,
                                           const IntegritySpec& spec) {
  auto it = by_name_.find(std::string(message_name));
  if (it == by_name_.end()) {
    return Error{"configure_integrity: no message named '" + std::string(message_name) + "'"};
  }
  Message& m = messages[it->second];
  IntegrityPlan plan;
  std::string error = detail::resolve_integrity(m, spec, plan);
  if (!error.empty()) return Error{"configure_integrity: " + error};
  m.integrity = spec;
  m.plan_.integrity = plan;
  return {};
}

const Message* Database::find_message(std::uint32_t id, bool is_extended) const {
  const std::uint32_t key = is_extended ? (id | 0x80000000U) : id;
  auto it = by_id_.find(key);
  return it == by_id_.end() ? nullptr : &messages[it->second];
}

const Message* Database::find_message(std::uint32_t id) const {
  if (const Message* m = find_message(id, false)) return m;
  return find_message(id, true);
}

const Message* Database::find_message(std::string_view message_name) const {
  auto it = by_name_.find(std::string(message_name));
  return it == by_name_.end() ? nullptr : &messages[it->second];
}

const Node* Database::find_node(std::string_view node_name) const {
  for (const Node& n : nodes) {
    if (n.name == node_name) return &n;
  }
  return nullptr;
}

const AttributeDefinition* Database::find_attribute_definition(std::string_view attr,
                                                               ObjectKind object) const {
  for (const AttributeDefinition& d : attribute_definitions) {
    if (d.name == attr && d.object == object) return &d;
  }
  return nullptr;
}

const Attribute* Database::find_attribute(std::string_view attr) const {
  return find_in(attributes, attr);
}

const ValueTable* Database::find_value_table(std::string_view table_name) const {
  for (const ValueTable& t : value_tables) {
    if (t.name == table_name) return &t;
  }
  return nullptr;
}

}  // namespace zeus::dbc
