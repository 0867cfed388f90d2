// The DBC model: what a .dbc file says, as plain values. A Database comes out of the parser
// already finalized (indexes and decode plans built); code that edits one calls finalize().
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <variant>
#include <vector>

#include "zeus/dbc/decode_plan.hpp"
#include "zeus/dbc/result.hpp"

namespace zeus::dbc {

// DBC "@1" is Intel (little endian), "@0" Motorola (big endian, start bit is the MSB).
enum class ByteOrder : std::uint8_t { kLittleEndian, kBigEndian };

// SIG_VALTYPE_ 1 = IEEE float, 2 = IEEE double; otherwise an integer.
enum class ValueType : std::uint8_t { kInteger, kFloat32, kFloat64 };

// A choice (VAL_ entry). The value is the raw integer, kept as the raw bit pattern the codec
// produces (sign-extended for signed signals), so lookups compare bits exactly.
struct Choice {
  std::int64_t value = 0;
  std::string label;
  friend bool operator==(const Choice&, const Choice&) = default;
};

// Inclusive range of multiplexor raw values selecting a multiplexed signal.
struct MuxRange {
  std::uint64_t low = 0;
  std::uint64_t high = 0;
  friend bool operator==(const MuxRange&, const MuxRange&) = default;
};

// Which multiplexor switch (by signal name) and which of its values make a signal present.
// Simple multiplexing `mN` is the single range {N, N} on the message's `M` signal; SG_MUL_VAL_
// (extended multiplexing) may name any multiplexor, several ranges, and cascade.
struct MuxSelector {
  std::string multiplexor;
  std::vector<MuxRange> ranges;
  bool extended = false;  // came from (or must be written as) SG_MUL_VAL_
  friend bool operator==(const MuxSelector&, const MuxSelector&) = default;
};

// BA_DEF_ value types.
enum class AttributeType : std::uint8_t { kInt, kHex, kFloat, kString, kEnum };

// The object kind an attribute or comment applies to. The relation kinds come from
// BA_DEF_REL_ / BA_REL_ (BU_BO_REL_, BU_SG_REL_, BU_EV_REL_).
enum class ObjectKind : std::uint8_t {
  kNetwork,
  kNode,
  kMessage,
  kSignal,
  kEnvVar,
  kNodeMessage,
  kNodeSignal,
  kNodeEnvVar,
};
// The BA_DEF_REL_ / BA_REL_ kinds (a node's relation to a message, signal or env var).
constexpr bool is_relation(ObjectKind k) {
  return k == ObjectKind::kNodeMessage || k == ObjectKind::kNodeSignal ||
         k == ObjectKind::kNodeEnvVar;
}

// Integers (INT, HEX, ENUM index) as int64, FLOAT as double, STRING (and enum names in
// BA_DEF_DEF_) as string — exactly as the file wrote them, so the writer reproduces them.
using AttributeValue = std::variant<std::int64_t, double, std::string>;

struct AttributeDefinition {
  std::string name;
  ObjectKind object = ObjectKind::kNetwork;
  AttributeType type = AttributeType::kInt;
  AttributeValue minimum = std::int64_t{0};  // INT/HEX/FLOAT only
  AttributeValue maximum = std::int64_t{0};
  std::vector<std::string> enum_values;         // ENUM only
  std::optional<AttributeValue> default_value;  // BA_DEF_DEF_ / BA_DEF_DEF_REL_
  friend bool operator==(const AttributeDefinition&, const AttributeDefinition&) = default;
};

struct Attribute {
  std::string name;
  AttributeValue value;
  friend bool operator==(const Attribute&, const Attribute&) = default;
};

// BA_REL_: an attribute on a (node, message|signal|env var) pair.
struct RelationAttribute {
  std::string name;
  ObjectKind object = ObjectKind::kNodeMessage;
  std::string node;
  std::uint32_t message_dbc_id = 0;  // raw DBC id (bit 31 = extended) for node-message/signal
  std::string signal;                // node-signal only
  std::string env_var;               // node-env-var only
  AttributeValue value;
  friend bool operator==(const RelationAttribute&, const RelationAttribute&) = default;
};

struct Signal {
  std::string name;
  std::uint32_t start_bit = 0;  // as written in the file (MSB for big endian)
  std::uint32_t length = 1;     // bits, 1..64
  ByteOrder byte_order = ByteOrder::kLittleEndian;
  bool is_signed = false;
  ValueType value_type = ValueType::kInteger;
  double factor = 1.0;
  double offset = 0.0;
  double minimum = 0.0;  // physical range; [0|0] in a file means "no range"
  double maximum = 0.0;
  std::string unit;
  std::vector<std::string> receivers;
  bool is_multiplexor = false;     // `M` or `mNM`
  std::optional<MuxSelector> mux;  // present only when this selector matches
  std::vector<Choice> choices;     // sorted by value
  std::string comment;
  std::vector<Attribute> attributes;
  std::optional<std::int64_t> initial_raw;  // GenSigStartValue (raw bits)

  bool has_range() const { return minimum != 0.0 || maximum != 0.0; }
  // Label of a raw value (the codec's raw_bits); empty when the signal has no such choice.
  std::string_view choice_label(std::uint64_t raw_bits) const;
  // Raw value of a choice label.
  std::optional<std::int64_t> choice_value(std::string_view label) const;
  const Attribute* find_attribute(std::string_view name) const;
  // How the codec reads its raw bits: unsigned, signed, IEEE float or double.
  PlanKind plan_kind() const noexcept;

  friend bool operator==(const Signal&, const Signal&) = default;
};

struct SignalGroup {
  std::string name;
  std::uint32_t repetitions = 1;
  std::vector<std::string> signals;
  friend bool operator==(const SignalGroup&, const SignalGroup&) = default;
};

// Message-level counter/checksum hooks (see integrity.hpp). Configured by data: from the DBC
// attributes ZeusChecksum / ZeusChecksumSignal / ZeusCounterSignal, or by
// Database::configure_integrity from a vehicle profile.
struct IntegritySpec {
  std::string checksum_scheme;  // a registered scheme name, e.g. "crc8_j1850"; empty: none
  std::string checksum_signal;  // signal holding the checksum
  std::string counter_signal;   // rolling counter signal; empty: none
  std::optional<std::uint64_t> counter_modulus;  // default 2^length of the counter signal
  friend bool operator==(const IntegritySpec&, const IntegritySpec&) = default;
};

struct Message {
  std::uint32_t id = 0;  // 11- or 29-bit identifier without flag bits
  bool extended = false;
  bool fd = false;  // VFrameFormat StandardCAN_FD / ExtendedCAN_FD
  std::string name;
  std::uint32_t length = 0;               // bytes (DLC decoded), up to 64
  std::string sender;                     // "Vector__XXX" when none
  std::vector<std::string> transmitters;  // BO_TX_BU_
  std::vector<Signal> signals;
  std::vector<SignalGroup> signal_groups;
  std::string comment;
  std::vector<Attribute> attributes;
  std::optional<std::uint32_t> cycle_time_ms;  // GenMsgCycleTime
  std::optional<IntegritySpec> integrity;

  // Raw DBC id: bit 31 set for extended frames.
  std::uint32_t dbc_id() const { return extended ? (id | 0x80000000U) : id; }
  const Signal* find_signal(std::string_view name) const;
  std::optional<std::size_t> signal_index(std::string_view name) const;
  const Attribute* find_attribute(std::string_view name) const;
  // Built by Database::finalize(); what codec.hpp runs.
  const MessagePlan& plan() const { return plan_; }

  friend bool operator==(const Message& a, const Message& b) {
    return a.id == b.id && a.extended == b.extended && a.fd == b.fd && a.name == b.name &&
           a.length == b.length && a.sender == b.sender && a.transmitters == b.transmitters &&
           a.signals == b.signals && a.signal_groups == b.signal_groups && a.comment == b.comment &&
           a.attributes == b.attributes && a.cycle_time_ms == b.cycle_time_ms &&
           a.integrity == b.integrity;
  }

 private:
  friend class Database;
  MessagePlan plan_;
};

struct Node {
  std::string name;
  std::string comment;
  std::vector<Attribute> attributes;
  friend bool operator==(const Node&, const Node&) = default;
};

struct ValueTable {
  std::string name;
  std::vector<Choice> choices;
  friend bool operator==(const ValueTable&, const ValueTable&) = default;
};

// EV_ lines are kept (and written back) though nothing in zeus uses them.
struct EnvironmentVariable {
  std::string name;
  std::uint32_t type = 0;  // 0 integer, 1 float, 2 string
  double minimum = 0.0;
  double maximum = 0.0;
  std::string unit;
  double initial_value = 0.0;
  std::uint32_t ev_id = 0;
  std::string access_type;  // e.g. DUMMY_NODE_VECTOR0
  std::vector<std::string> access_nodes;
  std::string comment;
  std::vector<Attribute> attributes;
  friend bool operator==(const EnvironmentVariable&, const EnvironmentVariable&) = default;
};

// BS_: optional baudrate:BTR1,BTR2.
struct BusTiming {
  std::uint64_t baudrate = 0;
  std::uint32_t btr1 = 0;
  std::uint32_t btr2 = 0;
  friend bool operator==(const BusTiming&, const BusTiming&) = default;
};

class Database {
 public:
  std::string version;
  std::vector<std::string> new_symbols;  // NS_
  std::optional<BusTiming> bus_timing;   // BS_
  std::vector<Node> nodes;
  std::vector<ValueTable> value_tables;
  std::vector<Message> messages;  // file order
  std::vector<EnvironmentVariable> env_vars;
  std::vector<AttributeDefinition> attribute_definitions;  // BA_DEF_ then BA_DEF_REL_
  std::vector<Attribute> attributes;                       // network-level BA_
  std::vector<RelationAttribute> relation_attributes;      // BA_REL_
  std::string comment;                                     // network CM_

  // Rebuilds lookup indexes and every message's decode plan. Call after editing messages.
  void finalize();

  const Message* find_message(std::uint32_t id, bool extended) const;
  // Any frame kind: standard first, then extended.
  const Message* find_message(std::uint32_t id) const;
  const Message* find_message(std::string_view name) const;
  const Node* find_node(std::string_view name) const;
  const AttributeDefinition* find_attribute_definition(std::string_view name,
                                                       ObjectKind object) const;
  const Attribute* find_attribute(std::string_view name) const;
  const ValueTable* find_value_table(std::string_view name) const;

  // Binds counter/checksum hooks to a message (see integrity.hpp for schemes). Fails naming the
  // message, signal or scheme that does not exist.
  Result<void> configure_integrity(std::string_view message_name, const IntegritySpec& spec);

  friend bool operator==(const Database& a, const Database& b) {
    return a.version == b.version && a.new_symbols == b.new_symbols &&
           a.bus_timing == b.bus_timing && a.nodes == b.nodes && a.value_tables == b.value_tables &&
           a.messages == b.messages && a.env_vars == b.env_vars &&
           a.attribute_definitions == b.attribute_definitions && a.attributes == b.attributes &&
           a.relation_attributes == b.relation_attributes && a.comment == b.comment;
  }

 private:
  std::unordered_map<std::uint64_t, std::size_t> by_id_;  // dbc_id -> messages index
  std::unordered_map<std::string, std::size_t> by_name_;
};

}  // namespace zeus::dbc
