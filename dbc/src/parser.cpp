// DBC statements -> model. One method per statement keyword; the post-pass is in
// parser_finish.cpp.
#include "zeus/dbc/parser.hpp"

#include <algorithm>
#include <array>

#include "encoding.hpp"
#include "parser_state.hpp"
#include "zeus/dbc/can_frame.hpp"
#include "zeus/dbc/text_file.hpp"

namespace zeus::dbc {
namespace {

using detail::Position;
using detail::SyntaxError;
using Status = std::optional<SyntaxError>;

#define ZEUS_TRY(expr)               \
  do {                               \
    if (auto e_ = (expr)) return e_; \
  } while (false)

constexpr std::array<std::string_view, 24> kKeywords = {"VERSION",
                                                        "NS_",
                                                        "BS_",
                                                        "BU_",
                                                        "VAL_TABLE_",
                                                        "BO_",
                                                        "SG_",
                                                        "BO_TX_BU_",
                                                        "CM_",
                                                        "BA_DEF_",
                                                        "BA_DEF_REL_",
                                                        "BA_DEF_DEF_",
                                                        "BA_DEF_DEF_REL_",
                                                        "BA_",
                                                        "BA_REL_",
                                                        "VAL_",
                                                        "SIG_VALTYPE_",
                                                        "SIG_GROUP_",
                                                        "SG_MUL_VAL_",
                                                        "EV_",
                                                        "ENVVAR_DATA_",
                                                        "SGTYPE_",
                                                        "SIG_TYPE_REF_",
                                                        "CAT_DEF_"};

// Statements we recognise but do not model; skipped with a warning.
constexpr std::array<std::string_view, 12> kIgnored = {
    "ENVVAR_DATA_", "SGTYPE_", "SGTYPE_VAL_", "SIG_TYPE_REF_",    "BA_SGTYPE_", "CAT_DEF_",
    "CAT_",         "FILTER",  "EV_DATA_",    "SIGTYPE_VALTYPE_", "BU_SG_REL_", "BU_EV_REL_"};

bool is_keyword(std::string_view id) {
  return std::find(kKeywords.begin(), kKeywords.end(), id) != kKeywords.end() ||
         std::find(kIgnored.begin(), kIgnored.end(), id) != kIgnored.end();
}

class Parser {
 public:
  Parser(std::string_view text, detail::ParseState& state) : sc_(text), st_(state) {}

  void run() {
    while (!sc_.at_end()) {
      if (Status e = statement()) {
        if (st_.options.strict) {
          st_.errors.push_back(diag(e->at, e->message));
          return;
        }
        st_.warnings.push_back(diag(e->at, e->message + " (statement skipped)"));
        if (in_message_header_) current_message_.reset();
        sc_.skip_statement();  // always consumes at least one byte: progress
      }
    }
  }

 private:
  Diagnostic diag(Position at, std::string message) const {
    return {st_.options.file_name, at.line, at.column, std::move(message)};
  }

  // ----- token helpers -----------------------------------------------------------------------
  Status ident(std::string& out, const char* what) {
    auto id = sc_.identifier();
    if (!id) return sc_.error(what);
    out.assign(*id);
    return std::nullopt;
  }
  Status str(std::string& out, const char* what) {
    const Position at = sc_.position();
    if (sc_.peek() != '"') return sc_.error(what);
    auto s = sc_.string();
    if (!s) return SyntaxError{at, std::string("unterminated string (") + what + ")"};
    out = std::move(*s);
    return std::nullopt;
  }
  Status uint(std::uint64_t& out, const char* what) {
    auto v = sc_.unsigned_integer();
    if (!v) return sc_.error(what);
    out = *v;
    return std::nullopt;
  }
  Status uint32(std::uint32_t& out, const char* what) {
    std::uint64_t v = 0;
    const Position at = sc_.position();
    ZEUS_TRY(uint(v, what));
    if (v > 0xFFFFFFFFULL)
      return SyntaxError{at, std::string(what) + " " + std::to_string(v) + " is out of range"};
    out = static_cast<std::uint32_t>(v);
    return std::nullopt;
  }
  Status integer(std::int64_t& out, const char* what) {
    auto v = sc_.integer();
    if (!v) return sc_.error(what);
    out = *v;
    return std::nullopt;
  }
  Status real(double& out, const char* what) {
    auto v = sc_.real();
    if (!v) return sc_.error(what);
    out = *v;
    return std::nullopt;
  }
  Status semicolon() {
    if (sc_.at_end()) return missing_semicolon_at_end();
    return sc_.expect(';');
  }
  // Some generators drop the last ';' of the file; nothing is lost, so only warn.
  Status missing_semicolon_at_end() {
    st_.warnings.push_back(diag(sc_.position(), "missing ';' at end of file"));
    return std::nullopt;
  }

  // ----- dispatch ----------------------------------------------------------------------------
  Status statement() {
    const Position at = sc_.position();
    const std::string_view kw = sc_.peek_identifier();
    if (kw.empty()) return sc_.error("a keyword (BO_, SG_, CM_, BA_, ...)");
    sc_.consume(kw);
    if (kw != "SG_") current_signal_context_ok_ = false;
    if (kw == "VERSION") return version();
    if (kw == "NS_") return new_symbols();
    if (kw == "BS_") return bus_timing();
    if (kw == "BU_") return nodes();
    if (kw == "VAL_TABLE_") return value_table();
    if (kw == "BO_") return message(at);
    if (kw == "SG_") return signal(at);
    if (kw == "BO_TX_BU_") return transmitters();
    if (kw == "CM_") return comment(at);
    if (kw == "BA_DEF_") return attribute_definition(false);
    if (kw == "BA_DEF_REL_") return attribute_definition(true);
    if (kw == "BA_DEF_DEF_") return attribute_default(false, at);
    if (kw == "BA_DEF_DEF_REL_") return attribute_default(true, at);
    if (kw == "BA_") return attribute(at);
    if (kw == "BA_REL_") return relation_attribute(at);
    if (kw == "VAL_") return choices(at);
    if (kw == "SIG_VALTYPE_") return value_type(at);
    if (kw == "SIG_GROUP_") return signal_group(at);
    if (kw == "SG_MUL_VAL_") return extended_mux(at);
    if (kw == "EV_") return env_var();
    if (std::find(kIgnored.begin(), kIgnored.end(), kw) != kIgnored.end()) {
      st_.warnings.push_back(diag(at, std::string(kw) + " statement is not supported; skipped"));
      sc_.skip_statement();
      return std::nullopt;
    }
    return SyntaxError{
        at, "expected a keyword (BO_, SG_, CM_, BA_, ...), found '" + std::string(kw) + "'"};
  }

  // ----- statements --------------------------------------------------------------------------
  Status version() { return str(st_.db.version, "a version string"); }

  Status new_symbols() {
    ZEUS_TRY(sc_.expect(':'));
    while (true) {
      const std::string_view id = sc_.peek_identifier();
      if (id.empty() || id == "BS_" || id == "BU_") break;
      // Symbols are indented; a keyword at column 1 starts the next statement.
      if (sc_.next_column() == 1 && is_keyword(id)) break;
      sc_.consume(id);
      st_.db.new_symbols.emplace_back(id);
    }
    return std::nullopt;
  }

  Status bus_timing() {
    ZEUS_TRY(sc_.expect(':'));
    if (!sc_.more_on_line()) return std::nullopt;
    const char c = sc_.peek_raw();
    if (c < '0' || c > '9') return std::nullopt;
    BusTiming t;
    ZEUS_TRY(uint(t.baudrate, "a baudrate"));
    if (sc_.accept(':')) {
      ZEUS_TRY(uint32(t.btr1, "BTR1"));
      ZEUS_TRY(sc_.expect(','));
      ZEUS_TRY(uint32(t.btr2, "BTR2"));
    }
    st_.db.bus_timing = t;
    return std::nullopt;
  }

  Status nodes() {
    ZEUS_TRY(sc_.expect(':'));
    while (true) {
      const std::string_view id = sc_.peek_identifier();
      if (id.empty() || is_keyword(id)) break;
      sc_.consume(id);
      if (st_.db.find_node(id) != nullptr) {
        st_.report(sc_.position(), "duplicate node '" + std::string(id) + "'", true);
        continue;
      }
      st_.db.nodes.push_back({std::string(id), {}, {}});
    }
    return std::nullopt;
  }

  Status choice_list(std::vector<Choice>& out) {
    while (!sc_.accept(';')) {
      if (sc_.at_end()) return missing_semicolon_at_end();
      Choice c;
      ZEUS_TRY(integer(c.value, "an integer value or ';'"));
      ZEUS_TRY(str(c.label, "a choice label string"));
      out.push_back(std::move(c));
    }
    return std::nullopt;
  }

  Status value_table() {
    ValueTable t;
    ZEUS_TRY(ident(t.name, "a value table name"));
    ZEUS_TRY(choice_list(t.choices));
    st_.db.value_tables.push_back(std::move(t));
    return std::nullopt;
  }

  Status message(Position at) {
    in_message_header_ = true;
    current_message_.reset();
    Message m;
    std::uint32_t dbc_id = 0;
    ZEUS_TRY(uint32(dbc_id, "a message id"));
    m.extended = (dbc_id & 0x80000000U) != 0;
    m.id = dbc_id & 0x7FFFFFFFU;
    if (!m.extended && m.id > CanFrame::kMaxExtendedId) {
      // No frame can carry it: a typo or a corrupt file, not an id to load.
      return SyntaxError{at, "message id " + std::to_string(dbc_id) +
                                 " does not fit 29 bits and has no extended flag (bit 31)"};
    }
    if (!m.extended && m.id > CanFrame::kMaxStandardId) {
      // opendbc writes 29-bit ids without the bit-31 flag; take them as extended.
      m.extended = true;
      st_.report(at,
                 "message id " + std::to_string(m.id) +
                     " does not fit 11 bits; taken as extended (bit 31 not set)",
                 false);
    }
    ZEUS_TRY(ident(m.name, "a message name"));
    ZEUS_TRY(sc_.expect(':'));
    ZEUS_TRY(uint32(m.length, "a message length (DLC)"));
    if (sc_.more_on_line() && Scanner::ident_start(sc_.peek_raw())) {
      ZEUS_TRY(ident(m.sender, "a sender node"));
    } else {
      m.sender = "Vector__XXX";
    }
    in_message_header_ = false;
    if (auto it = st_.by_dbc_id.find(dbc_id); it != st_.by_dbc_id.end()) {
      st_.report(at,
                 "duplicate message id " + std::to_string(m.id) + " ('" + m.name + "' and '" +
                     st_.db.messages[it->second].name + "')",
                 true);
    }
    st_.by_dbc_id.emplace(dbc_id, st_.db.messages.size());
    st_.db.messages.push_back(std::move(m));
    st_.sources.push_back({at, {}, {}});
    current_message_ = st_.db.messages.size() - 1;
    current_signal_context_ok_ = true;
    return std::nullopt;
  }

  Status signal(Position at) {
    Signal s;
    detail::SignalSource src{at, std::nullopt};
    ZEUS_TRY(ident(s.name, "a signal name"));
    if (sc_.peek() != ':') {
      const Position mux_at = sc_.position();
      std::string mux;
      ZEUS_TRY(ident(mux, "a multiplexer indicator (M, mN or mNM) or ':'"));
      if (mux == "M") {
        s.is_multiplexor = true;
      } else if (mux == "m" && !st_.options.strict) {
        // A bare `m` selects nothing: kept as a plain signal, as cantools does.
        st_.report(mux_at,
                   "signal '" + s.name +
                       "': multiplexer indicator 'm' without a value; "
                       "taken as a plain signal",
                   false);
      } else if (mux.size() >= 2 && mux[0] == 'm') {
        std::string_view digits = mux;
        digits.remove_prefix(1);
        if (digits.back() == 'M') {
          s.is_multiplexor = true;
          digits.remove_suffix(1);
        }
        std::uint64_t v = 0;
        auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
        if (digits.empty() || ec != std::errc() || end != digits.data() + digits.size()) {
          return SyntaxError{
              mux_at, "expected a multiplexer indicator (M, mN or mNM), found '" + mux + "'"};
        }
        src.simple_mux_value = v;
      } else {
        return SyntaxError{mux_at,
                           "expected a multiplexer indicator (M, mN or mNM), found '" + mux + "'"};
      }
    }
    ZEUS_TRY(sc_.expect(':'));
    ZEUS_TRY(uint32(s.start_bit, "a start bit"));
    ZEUS_TRY(sc_.expect('|'));
    ZEUS_TRY(uint32(s.length, "a signal length"));
    ZEUS_TRY(sc_.expect('@'));
    if (sc_.accept('1')) {
      s.byte_order = ByteOrder::kLittleEndian;
    } else if (sc_.accept('0')) {
      s.byte_order = ByteOrder::kBigEndian;
    } else {
      return sc_.error("byte order 0 (big endian) or 1 (little endian)");
    }
    if (sc_.accept('-')) {
      s.is_signed = true;
    } else if (!sc_.accept('+')) {
      return sc_.error("'+' (unsigned) or '-' (signed)");
    }
    ZEUS_TRY(sc_.expect('('));
    ZEUS_TRY(real(s.factor, "a factor"));
    ZEUS_TRY(sc_.expect(','));
    ZEUS_TRY(real(s.offset, "an offset"));
    ZEUS_TRY(sc_.expect(')'));
    ZEUS_TRY(sc_.expect('['));
    ZEUS_TRY(real(s.minimum, "a minimum"));
    ZEUS_TRY(sc_.expect('|'));
    ZEUS_TRY(real(s.maximum, "a maximum"));
    ZEUS_TRY(sc_.expect(']'));
    ZEUS_TRY(str(s.unit, "a unit string"));
    while (sc_.more_on_line()) {
      if (sc_.peek_raw() == ',') {
        sc_.accept(',');
        continue;
      }
      std::string receiver;
      ZEUS_TRY(ident(receiver, "a receiver node"));
      s.receivers.push_back(std::move(receiver));
    }
    if (!current_message_) {
      st_.report(at, "signal '" + s.name + "' outside a message (no BO_ before it); dropped", true);
      return std::nullopt;
    }
    Message& m = st_.db.messages[*current_message_];
    if (!st_.sources[*current_message_].signal_names.insert(s.name).second) {
      st_.report(at, "duplicate signal '" + s.name + "' in message '" + m.name + "'", true);
      return std::nullopt;
    }
    m.signals.push_back(std::move(s));
    st_.sources[*current_message_].signals.push_back(src);
    return std::nullopt;
  }

  Status transmitters() {
    std::uint32_t id = 0;
    const Position at = sc_.position();
    ZEUS_TRY(uint32(id, "a message id"));
    ZEUS_TRY(sc_.expect(':'));
    std::vector<std::string> nodes_list;
    while (!sc_.accept(';')) {
      if (sc_.accept(',')) continue;
      std::string n;
      ZEUS_TRY(ident(n, "a transmitter node, ',' or ';'"));
      nodes_list.push_back(std::move(n));
    }
    if (Message* m = message_by_id(id, at, "BO_TX_BU_")) {
      for (auto& n : nodes_list) m->transmitters.push_back(std::move(n));
    }
    return std::nullopt;
  }

  Message* message_by_id(std::uint32_t dbc_id, Position at, std::string_view what) {
    auto it = st_.by_dbc_id.find(dbc_id);
    if (it == st_.by_dbc_id.end()) {
      st_.report(at, std::string(what) + " refers to unknown message id " + std::to_string(dbc_id),
                 false);
      return nullptr;
    }
    return &st_.db.messages[it->second];
  }

  Signal* signal_by_name(std::uint32_t dbc_id, const std::string& name, Position at,
                         std::string_view what) {
    Message* m = message_by_id(dbc_id, at, what);
    if (m == nullptr) return nullptr;
    for (Signal& s : m->signals) {
      if (s.name == name) return &s;
    }
    st_.report(
        at,
        std::string(what) + " refers to unknown signal '" + name + "' in message '" + m->name + "'",
        false);
    return nullptr;
  }

  Node* node_by_name(const std::string& name, Position at, std::string_view what) {
    for (Node& n : st_.db.nodes) {
      if (n.name == name) return &n;
    }
    st_.report(at, std::string(what) + " refers to unknown node '" + name + "'", false);
    return nullptr;
  }

  EnvironmentVariable* env_by_name(const std::string& name, Position at, std::string_view what) {
    for (EnvironmentVariable& e : st_.db.env_vars) {
      if (e.name == name) return &e;
    }
    st_.report(at, std::string(what) + " refers to unknown environment variable '" + name + "'",
               false);
    return nullptr;
  }

  Status comment(Position at) {
    std::string text;
    if (sc_.peek() == '"') {
      ZEUS_TRY(str(text, "a comment string"));
      ZEUS_TRY(semicolon());
      st_.db.comment = std::move(text);
      return std::nullopt;
    }
    if (sc_.accept_keyword("BU_")) {
      std::string name;
      ZEUS_TRY(ident(name, "a node name"));
      ZEUS_TRY(str(text, "a comment string"));
      ZEUS_TRY(semicolon());
      if (Node* n = node_by_name(name, at, "CM_ BU_")) n->comment = std::move(text);
    } else if (sc_.accept_keyword("BO_")) {
      std::uint32_t id = 0;
      ZEUS_TRY(uint32(id, "a message id"));
      ZEUS_TRY(str(text, "a comment string"));
      ZEUS_TRY(semicolon());
      if (Message* m = message_by_id(id, at, "CM_ BO_")) m->comment = std::move(text);
    } else if (sc_.accept_keyword("SG_")) {
      std::uint32_t id = 0;
      std::string name;
      ZEUS_TRY(uint32(id, "a message id"));
      ZEUS_TRY(ident(name, "a signal name"));
      ZEUS_TRY(str(text, "a comment string"));
      ZEUS_TRY(semicolon());
      if (Signal* s = signal_by_name(id, name, at, "CM_ SG_")) s->comment = std::move(text);
    } else if (sc_.accept_keyword("EV_")) {
      std::string name;
      ZEUS_TRY(ident(name, "an environment variable name"));
      ZEUS_TRY(str(text, "a comment string"));
      ZEUS_TRY(semicolon());
      if (EnvironmentVariable* e = env_by_name(name, at, "CM_ EV_")) e->comment = std::move(text);
    } else {
      return sc_.error("BU_, BO_, SG_, EV_ or a comment string");
    }
    return std::nullopt;
  }

  Status attribute_definition(bool relation) {
    AttributeDefinition d;
    if (relation) {
      if (sc_.accept_keyword("BU_BO_REL_")) {
        d.object = ObjectKind::kNodeMessage;
      } else if (sc_.accept_keyword("BU_SG_REL_")) {
        d.object = ObjectKind::kNodeSignal;
      } else if (sc_.accept_keyword("BU_EV_REL_")) {
        d.object = ObjectKind::kNodeEnvVar;
      } else {
        return sc_.error("BU_BO_REL_, BU_SG_REL_ or BU_EV_REL_");
      }
    } else if (sc_.accept_keyword("BU_")) {
      d.object = ObjectKind::kNode;
    } else if (sc_.accept_keyword("BO_")) {
      d.object = ObjectKind::kMessage;
    } else if (sc_.accept_keyword("SG_")) {
      d.object = ObjectKind::kSignal;
    } else if (sc_.accept_keyword("EV_")) {
      d.object = ObjectKind::kEnvVar;
    } else {
      d.object = ObjectKind::kNetwork;
    }
    ZEUS_TRY(str(d.name, "an attribute name string"));
    std::string type;
    ZEUS_TRY(ident(type, "an attribute type (INT, HEX, FLOAT, STRING, ENUM)"));
    if (type == "INT" || type == "HEX") {
      d.type = type == "INT" ? AttributeType::kInt : AttributeType::kHex;
      ZEUS_TRY(number_value(d.minimum, true, "a minimum"));
      ZEUS_TRY(number_value(d.maximum, true, "a maximum"));
    } else if (type == "FLOAT") {
      d.type = AttributeType::kFloat;
      ZEUS_TRY(number_value(d.minimum, false, "a minimum"));
      ZEUS_TRY(number_value(d.maximum, false, "a maximum"));
    } else if (type == "STRING") {
      d.type = AttributeType::kString;
    } else if (type == "ENUM") {
      d.type = AttributeType::kEnum;
      while (sc_.peek() == '"') {
        std::string v;
        ZEUS_TRY(str(v, "an enum value string"));
        d.enum_values.push_back(std::move(v));
        if (!sc_.accept(',')) break;
      }
    } else {
      return SyntaxError{sc_.position(),
                         "expected an attribute type (INT, HEX, FLOAT, STRING, "
                         "ENUM), found '" +
                             type + "'"};
    }
    ZEUS_TRY(semicolon());
    st_.db.attribute_definitions.push_back(std::move(d));
    return std::nullopt;
  }

  // Integer when the text is an integer (and `integral` asks for it), else a double.
  Status number_value(AttributeValue& out, bool integral, const char* what) {
    if (integral) {
      if (auto v = sc_.integer()) {
        out = *v;
        return std::nullopt;
      }
    }
    double d = 0;
    ZEUS_TRY(real(d, what));
    out = d;
    return std::nullopt;
  }

  AttributeDefinition* definition(const std::string& name, bool relation) {
    for (AttributeDefinition& d : st_.db.attribute_definitions) {
      if (d.name == name && is_relation(d.object) == relation) return &d;
    }
    return nullptr;
  }

  // A value typed by the attribute's definition (strings stay strings whatever the type).
  Status attribute_value(const AttributeDefinition* def, AttributeValue& out) {
    if (sc_.peek() == '"') {
      std::string s;
      ZEUS_TRY(str(s, "an attribute value"));
      out = std::move(s);
      return std::nullopt;
    }
    const bool integral = def == nullptr || def->type != AttributeType::kFloat;
    return number_value(out, integral, "an attribute value");
  }

  Status attribute_default(bool relation, Position at) {
    std::string name;
    ZEUS_TRY(str(name, "an attribute name string"));
    AttributeDefinition* def = definition(name, relation);
    AttributeValue v;
    ZEUS_TRY(attribute_value(def, v));
    ZEUS_TRY(semicolon());
    if (def == nullptr) {
      st_.report(at, "default for undefined attribute '" + name + "'", false);
      return std::nullopt;
    }
    def->default_value = std::move(v);
    return std::nullopt;
  }

  static void set_attribute(std::vector<Attribute>& attrs, std::string name, AttributeValue v) {
    for (Attribute& a : attrs) {
      if (a.name == name) {
        a.value = std::move(v);  // a repeated BA_ overrides, as in CANdb++
        return;
      }
    }
    attrs.push_back({std::move(name), std::move(v)});
  }

  Status attribute(Position at) {
    std::string name;
    ZEUS_TRY(str(name, "an attribute name string"));
    const AttributeDefinition* def = definition(name, false);
    if (def == nullptr) st_.report(at, "value for undefined attribute '" + name + "'", false);
    AttributeValue v;
    if (sc_.accept_keyword("BU_")) {
      std::string node;
      ZEUS_TRY(ident(node, "a node name"));
      ZEUS_TRY(attribute_value(def, v));
      ZEUS_TRY(semicolon());
      if (Node* n = node_by_name(node, at, "BA_ BU_")) set_attribute(n->attributes, name, v);
    } else if (sc_.accept_keyword("BO_")) {
      std::uint32_t id = 0;
      ZEUS_TRY(uint32(id, "a message id"));
      ZEUS_TRY(attribute_value(def, v));
      ZEUS_TRY(semicolon());
      if (Message* m = message_by_id(id, at, "BA_ BO_")) set_attribute(m->attributes, name, v);
    } else if (sc_.accept_keyword("SG_")) {
      std::uint32_t id = 0;
      std::string sig;
      ZEUS_TRY(uint32(id, "a message id"));
      ZEUS_TRY(ident(sig, "a signal name"));
      ZEUS_TRY(attribute_value(def, v));
      ZEUS_TRY(semicolon());
      if (Signal* s = signal_by_name(id, sig, at, "BA_ SG_")) set_attribute(s->attributes, name, v);
    } else if (sc_.accept_keyword("EV_")) {
      std::string ev;
      ZEUS_TRY(ident(ev, "an environment variable name"));
      ZEUS_TRY(attribute_value(def, v));
      ZEUS_TRY(semicolon());
      if (EnvironmentVariable* e = env_by_name(ev, at, "BA_ EV_")) {
        set_attribute(e->attributes, name, v);
      }
    } else {
      ZEUS_TRY(attribute_value(def, v));
      ZEUS_TRY(semicolon());
      set_attribute(st_.db.attributes, name, v);
    }
    return std::nullopt;
  }

  Status relation_attribute(Position at) {
    RelationAttribute r;
    ZEUS_TRY(str(r.name, "an attribute name string"));
    const AttributeDefinition* def = definition(r.name, true);
    if (def == nullptr) st_.report(at, "value for undefined attribute '" + r.name + "'", false);
    if (sc_.accept_keyword("BU_BO_REL_")) {
      r.object = ObjectKind::kNodeMessage;
      ZEUS_TRY(ident(r.node, "a node name"));
      ZEUS_TRY(uint32(r.message_dbc_id, "a message id"));
    } else if (sc_.accept_keyword("BU_SG_REL_")) {
      r.object = ObjectKind::kNodeSignal;
      ZEUS_TRY(ident(r.node, "a node name"));
      if (!sc_.accept_keyword("SG_")) return sc_.error("SG_");
      ZEUS_TRY(uint32(r.message_dbc_id, "a message id"));
      ZEUS_TRY(ident(r.signal, "a signal name"));
    } else if (sc_.accept_keyword("BU_EV_REL_")) {
      r.object = ObjectKind::kNodeEnvVar;
      ZEUS_TRY(ident(r.node, "a node name"));
      ZEUS_TRY(ident(r.env_var, "an environment variable name"));
    } else {
      return sc_.error("BU_BO_REL_, BU_SG_REL_ or BU_EV_REL_");
    }
    ZEUS_TRY(attribute_value(def, r.value));
    ZEUS_TRY(semicolon());
    st_.db.relation_attributes.push_back(std::move(r));
    return std::nullopt;
  }

  Status choices(Position at) {
    if (Scanner::ident_start(sc_.peek())) {
      std::string ev;
      ZEUS_TRY(ident(ev, "a message id or environment variable name"));
      std::vector<Choice> list;
      ZEUS_TRY(choice_list(list));
      st_.report(at, "value descriptions for environment variable '" + ev + "' are not kept",
                 false);
      return std::nullopt;
    }
    std::uint32_t id = 0;
    std::string sig;
    ZEUS_TRY(uint32(id, "a message id"));
    ZEUS_TRY(ident(sig, "a signal name"));
    std::vector<Choice> list;
    ZEUS_TRY(choice_list(list));
    if (Signal* s = signal_by_name(id, sig, at, "VAL_")) s->choices = std::move(list);
    return std::nullopt;
  }

  Status value_type(Position at) {
    std::uint32_t id = 0;
    std::string sig;
    ZEUS_TRY(uint32(id, "a message id"));
    ZEUS_TRY(ident(sig, "a signal name"));
    sc_.accept(':');
    std::uint64_t kind = 0;
    const Position kind_at = sc_.position();
    ZEUS_TRY(uint(kind, "a value type (0 integer, 1 float, 2 double)"));
    ZEUS_TRY(semicolon());
    if (kind > 2) {
      return SyntaxError{kind_at, "expected a value type (0 integer, 1 float, 2 double), found '" +
                                      std::to_string(kind) + "'"};
    }
    if (Signal* s = signal_by_name(id, sig, at, "SIG_VALTYPE_")) {
      s->value_type =
          kind == 1 ? ValueType::kFloat32 : (kind == 2 ? ValueType::kFloat64 : ValueType::kInteger);
    }
    return std::nullopt;
  }

  Status signal_group(Position at) {
    std::uint32_t id = 0;
    SignalGroup g;
    ZEUS_TRY(uint32(id, "a message id"));
    ZEUS_TRY(ident(g.name, "a signal group name"));
    ZEUS_TRY(uint32(g.repetitions, "a repetition count"));
    ZEUS_TRY(sc_.expect(':'));
    while (!sc_.accept(';')) {
      if (sc_.accept(',')) continue;
      std::string s;
      ZEUS_TRY(ident(s, "a signal name or ';'"));
      g.signals.push_back(std::move(s));
    }
    if (Message* m = message_by_id(id, at, "SIG_GROUP_")) m->signal_groups.push_back(std::move(g));
    return std::nullopt;
  }

  Status extended_mux(Position at) {
    std::uint32_t id = 0;
    std::string sig;
    MuxSelector sel;
    sel.extended = true;
    ZEUS_TRY(uint32(id, "a message id"));
    ZEUS_TRY(ident(sig, "a signal name"));
    ZEUS_TRY(ident(sel.multiplexor, "a multiplexor signal name"));
    do {
      MuxRange r;
      ZEUS_TRY(uint(r.low, "a range start"));
      ZEUS_TRY(sc_.expect('-'));
      auto high = sc_.unsigned_here();
      if (!high) return sc_.error("a range end");
      r.high = *high;
      if (r.high < r.low) {
        st_.report(at,
                   "SG_MUL_VAL_ range " + std::to_string(r.low) + "-" + std::to_string(r.high) +
                       " is empty",
                   true);
      }
      sel.ranges.push_back(r);
    } while (sc_.accept(','));
    ZEUS_TRY(semicolon());
    if (Signal* s = signal_by_name(id, sig, at, "SG_MUL_VAL_")) {
      if (s->mux && s->mux->extended) {
        st_.report(at, "signal '" + sig + "' has more than one SG_MUL_VAL_; the last one is kept",
                   false);
      }
      s->mux = std::move(sel);
    }
    return std::nullopt;
  }

  Status env_var() {
    EnvironmentVariable e;
    ZEUS_TRY(ident(e.name, "an environment variable name"));
    ZEUS_TRY(sc_.expect(':'));
    ZEUS_TRY(uint32(e.type, "a variable type (0 int, 1 float, 2 string)"));
    ZEUS_TRY(sc_.expect('['));
    ZEUS_TRY(real(e.minimum, "a minimum"));
    ZEUS_TRY(sc_.expect('|'));
    ZEUS_TRY(real(e.maximum, "a maximum"));
    ZEUS_TRY(sc_.expect(']'));
    ZEUS_TRY(str(e.unit, "a unit string"));
    ZEUS_TRY(real(e.initial_value, "an initial value"));
    ZEUS_TRY(uint32(e.ev_id, "an environment variable id"));
    ZEUS_TRY(ident(e.access_type, "an access type (DUMMY_NODE_VECTORn)"));
    while (!sc_.accept(';')) {
      if (sc_.accept(',')) continue;
      std::string n;
      ZEUS_TRY(ident(n, "an access node or ';'"));
      e.access_nodes.push_back(std::move(n));
    }
    st_.db.env_vars.push_back(std::move(e));
    return std::nullopt;
  }

  using Scanner = detail::Scanner;
  Scanner sc_;
  detail::ParseState& st_;
  std::optional<std::size_t> current_message_;
  bool in_message_header_ = false;
  bool current_signal_context_ok_ = false;
};

#undef ZEUS_TRY

}  // namespace

std::string Diagnostic::to_string() const {
  if (line == 0) return file + ": " + message;  // about the file as a whole
  return file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + message;
}

std::string ParseResult::error_message() const {
  std::string out;
  for (const Diagnostic& d : errors) {
    if (!out.empty()) out += '\n';
    out += d.to_string();
  }
  return out;
}

ParseResult parse_string(std::string_view text, const ParseOptions& options) {
  detail::ParseState state;
  state.options = options;
  ParseResult result;
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  if (options.strict && text.find_first_not_of(" \t\r\n") == std::string_view::npos) {
    result.errors.push_back({options.file_name, 0, 0, "empty DBC file (no statements)"});
    return result;
  }
  std::string converted;
  const auto invalid = options.encoding == TextEncoding::kCp1252 ? std::optional<std::size_t>(0)
                                                                 : detail::find_invalid_utf8(text);
  if (invalid) {
    if (options.encoding == TextEncoding::kUtf8) {
      // Report where the bad byte is, in lines and columns.
      std::uint32_t line = 1, col = 1;
      for (std::size_t i = 0; i < *invalid; ++i) {
        if (text[i] == '\n') {
          ++line;
          col = 1;
        } else {
          ++col;
        }
      }
      result.errors.push_back({options.file_name, line, col, "invalid UTF-8 byte"});
      return result;
    }
    converted = detail::cp1252_to_utf8(text);
    text = converted;
  }
  Parser parser(text, state);
  parser.run();
  if (state.errors.empty()) detail::finish_and_validate(state);
  result.warnings = std::move(state.warnings);
  if (!state.errors.empty()) {
    result.errors = std::move(state.errors);
    return result;
  }
  state.db.finalize();
  result.database = std::move(state.db);
  return result;
}

ParseResult parse_file(const std::filesystem::path& path, ParseOptions options) {
  options.file_name = path.string();
  auto text = read_text_file(path);
  if (!text) {
    // The message starts with the path, which the diagnostic already names.
    std::string reason = text.error_message();
    if (reason.starts_with(options.file_name + ": ")) reason.erase(0, options.file_name.size() + 2);
    ParseResult r;
    r.errors.push_back({options.file_name, 0, 0, std::move(reason)});
    return r;
  }
  return parse_string(*text, options);
}

}  // namespace zeus::dbc
