// Database -> DBC text in the order CANdb++ writes it. Doubles are written shortest
// round-trip (std::to_chars), so parse(write(db)) == db exactly.
#include "zeus/dbc/writer.hpp"

#include <charconv>
#include <fstream>

namespace zeus::dbc {
namespace {

class Out {
 public:
  Out& operator<<(std::string_view s) {
    text_.append(s);
    return *this;
  }
  Out& operator<<(char c) {
    text_.push_back(c);
    return *this;
  }
  Out& operator<<(std::uint64_t v) { return *this << std::to_string(v); }
  Out& operator<<(std::uint32_t v) { return *this << std::to_string(v); }
  Out& operator<<(std::int64_t v) { return *this << std::to_string(v); }
  // Always with a '.' or exponent so it reads back as a double, never as an integer.
  Out& real(double v) {
    char buf[64];
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
    std::string_view s(buf, ec == std::errc() ? static_cast<std::size_t>(end - buf) : 0);
    text_.append(s);
    if (s.find_first_of(".eEn") == std::string_view::npos) text_.append(".0");
    return *this;
  }
  Out& quoted(std::string_view s) {
    text_.push_back('"');
    for (char c : s) {
      if (c == '"' || c == '\\') text_.push_back('\\');
      text_.push_back(c);
    }
    text_.push_back('"');
    return *this;
  }
  Out& value(const AttributeValue& v) {
    if (const auto* i = std::get_if<std::int64_t>(&v)) return *this << *i;
    if (const auto* d = std::get_if<double>(&v)) return real(*d);
    return quoted(std::get<std::string>(v));
  }
  Out& list(const std::vector<std::string>& items, char sep) {
    for (std::size_t i = 0; i < items.size(); ++i) {
      if (i != 0) text_.push_back(sep);
      text_.append(items[i]);
    }
    return *this;
  }
  std::string take() { return std::move(text_); }

 private:
  std::string text_;
};

const char* object_keyword(ObjectKind k) {
  switch (k) {
    case ObjectKind::kNetwork:
      return "";
    case ObjectKind::kNode:
      return "BU_ ";
    case ObjectKind::kMessage:
      return "BO_ ";
    case ObjectKind::kSignal:
      return "SG_ ";
    case ObjectKind::kEnvVar:
      return "EV_ ";
    case ObjectKind::kNodeMessage:
      return "BU_BO_REL_ ";
    case ObjectKind::kNodeSignal:
      return "BU_SG_REL_ ";
    case ObjectKind::kNodeEnvVar:
      return "BU_EV_REL_ ";
  }
  return "";
}

void write_signal(Out& o, const Signal& s) {
  o << " SG_ " << s.name << ' ';
  if (s.mux) o << 'm' << (s.mux->ranges.empty() ? 0 : s.mux->ranges.front().low);
  if (s.is_multiplexor) o << 'M';
  if (s.mux || s.is_multiplexor) o << ' ';
  o << ": " << s.start_bit << '|' << s.length << '@'
    << (s.byte_order == ByteOrder::kLittleEndian ? '1' : '0') << (s.is_signed ? '-' : '+') << " (";
  o.real(s.factor) << ',';
  o.real(s.offset) << ") [";
  o.real(s.minimum) << '|';
  o.real(s.maximum) << "] ";
  o.quoted(s.unit);
  if (!s.receivers.empty()) o << ' ';
  o.list(s.receivers, ',') << '\n';
}

void write_definitions(Out& o, const Database& db) {
  for (const AttributeDefinition& d : db.attribute_definitions) {
    o << (is_relation(d.object) ? "BA_DEF_REL_ " : "BA_DEF_ ") << object_keyword(d.object);
    o.quoted(d.name) << ' ';
    switch (d.type) {
      case AttributeType::kInt:
      case AttributeType::kHex:
        o << (d.type == AttributeType::kInt ? "INT " : "HEX ");
        o.value(d.minimum) << ' ';
        o.value(d.maximum);
        break;
      case AttributeType::kFloat:
        o << "FLOAT ";
        o.value(d.minimum) << ' ';
        o.value(d.maximum);
        break;
      case AttributeType::kString:
        o << "STRING ";
        break;
      case AttributeType::kEnum:
        o << "ENUM ";
        for (std::size_t i = 0; i < d.enum_values.size(); ++i) {
          if (i != 0) o << ',';
          o.quoted(d.enum_values[i]);
        }
        break;
    }
    o << ";\n";
  }
  for (const AttributeDefinition& d : db.attribute_definitions) {
    if (!d.default_value) continue;
    o << (is_relation(d.object) ? "BA_DEF_DEF_REL_ " : "BA_DEF_DEF_ ");
    o.quoted(d.name) << ' ';
    o.value(*d.default_value) << ";\n";
  }
}

void write_attributes(Out& o, const Database& db) {
  for (const Attribute& a : db.attributes) {
    o << "BA_ ";
    o.quoted(a.name) << ' ';
    o.value(a.value) << ";\n";
  }
  for (const Node& n : db.nodes) {
    for (const Attribute& a : n.attributes) {
      o << "BA_ ";
      o.quoted(a.name) << " BU_ " << n.name << ' ';
      o.value(a.value) << ";\n";
    }
  }
  for (const Message& m : db.messages) {
    for (const Attribute& a : m.attributes) {
      o << "BA_ ";
      o.quoted(a.name) << " BO_ " << m.dbc_id() << ' ';
      o.value(a.value) << ";\n";
    }
  }
  for (const Message& m : db.messages) {
    for (const Signal& s : m.signals) {
      for (const Attribute& a : s.attributes) {
        o << "BA_ ";
        o.quoted(a.name) << " SG_ " << m.dbc_id() << ' ' << s.name << ' ';
        o.value(a.value) << ";\n";
      }
    }
  }
  for (const EnvironmentVariable& e : db.env_vars) {
    for (const Attribute& a : e.attributes) {
      o << "BA_ ";
      o.quoted(a.name) << " EV_ " << e.name << ' ';
      o.value(a.value) << ";\n";
    }
  }
  for (const RelationAttribute& r : db.relation_attributes) {
    o << "BA_REL_ ";
    o.quoted(r.name) << ' ' << object_keyword(r.object) << r.node << ' ';
    if (r.object == ObjectKind::kNodeMessage) o << r.message_dbc_id << ' ';
    if (r.object == ObjectKind::kNodeSignal) {
      o << "SG_ " << r.message_dbc_id << ' ' << r.signal << ' ';
    }
    if (r.object == ObjectKind::kNodeEnvVar) o << r.env_var << ' ';
    o.value(r.value) << ";\n";
  }
}

void write_comments(Out& o, const Database& db) {
  if (!db.comment.empty()) {
    o << "CM_ ";
    o.quoted(db.comment) << ";\n";
  }
  for (const Node& n : db.nodes) {
    if (n.comment.empty()) continue;
    o << "CM_ BU_ " << n.name << ' ';
    o.quoted(n.comment) << ";\n";
  }
  for (const Message& m : db.messages) {
    if (!m.comment.empty()) {
      o << "CM_ BO_ " << m.dbc_id() << ' ';
      o.quoted(m.comment) << ";\n";
    }
    for (const Signal& s : m.signals) {
      if (s.comment.empty()) continue;
      o << "CM_ SG_ " << m.dbc_id() << ' ' << s.name << ' ';
      o.quoted(s.comment) << ";\n";
    }
  }
  for (const EnvironmentVariable& e : db.env_vars) {
    if (e.comment.empty()) continue;
    o << "CM_ EV_ " << e.name << ' ';
    o.quoted(e.comment) << ";\n";
  }
}

}  // namespace

std::string write_string(const Database& db) {
  Out o;
  o << "VERSION ";
  o.quoted(db.version) << "\n\n\nNS_ :\n";
  for (const std::string& s : db.new_symbols) o << '\t' << s << '\n';
  o << "\nBS_:";
  if (db.bus_timing) {
    o << ' ' << db.bus_timing->baudrate << ':' << db.bus_timing->btr1 << ',' << db.bus_timing->btr2;
  }
  o << "\n\nBU_:";
  for (const Node& n : db.nodes) o << ' ' << n.name;
  o << "\n";
  for (const ValueTable& t : db.value_tables) {
    o << "VAL_TABLE_ " << t.name;
    for (const Choice& c : t.choices) {
      o << ' ' << c.value << ' ';
      o.quoted(c.label);
    }
    o << " ;\n";
  }
  o << '\n';
  for (const Message& m : db.messages) {
    o << "\nBO_ " << m.dbc_id() << ' ' << m.name << ": " << m.length << ' '
      << (m.sender.empty() ? std::string_view("Vector__XXX") : std::string_view(m.sender)) << '\n';
    for (const Signal& s : m.signals) write_signal(o, s);
  }
  o << "\n\n";
  for (const Message& m : db.messages) {
    if (m.transmitters.empty()) continue;
    o << "BO_TX_BU_ " << m.dbc_id() << " : ";
    o.list(m.transmitters, ',') << ";\n";
  }
  o << '\n';
  for (const EnvironmentVariable& e : db.env_vars) {
    o << "EV_ " << e.name << ": " << e.type << " [";
    o.real(e.minimum) << '|';
    o.real(e.maximum) << "] ";
    o.quoted(e.unit) << ' ';
    o.real(e.initial_value) << ' ' << e.ev_id << ' ' << e.access_type << ' ';
    o.list(e.access_nodes, ',') << ";\n";
  }
  o << '\n';
  write_comments(o, db);
  write_definitions(o, db);
  write_attributes(o, db);
  for (const Message& m : db.messages) {
    for (const Signal& s : m.signals) {
      if (s.choices.empty()) continue;
      o << "VAL_ " << m.dbc_id() << ' ' << s.name;
      for (const Choice& c : s.choices) {
        o << ' ' << c.value << ' ';
        o.quoted(c.label);
      }
      o << " ;\n";
    }
  }
  for (const Message& m : db.messages) {
    for (const SignalGroup& g : m.signal_groups) {
      o << "SIG_GROUP_ " << m.dbc_id() << ' ' << g.name << ' ' << g.repetitions << " : ";
      o.list(g.signals, ' ') << ";\n";
    }
  }
  for (const Message& m : db.messages) {
    for (const Signal& s : m.signals) {
      if (s.value_type == ValueType::kInteger) continue;
      o << "SIG_VALTYPE_ " << m.dbc_id() << ' ' << s.name << " : "
        << (s.value_type == ValueType::kFloat32 ? '1' : '2') << ";\n";
    }
  }
  for (const Message& m : db.messages) {
    for (const Signal& s : m.signals) {
      if (!s.mux || !s.mux->extended) continue;
      o << "SG_MUL_VAL_ " << m.dbc_id() << ' ' << s.name << ' ' << s.mux->multiplexor << ' ';
      for (std::size_t i = 0; i < s.mux->ranges.size(); ++i) {
        if (i != 0) o << ", ";
        o << s.mux->ranges[i].low << '-' << s.mux->ranges[i].high;
      }
      o << ";\n";
    }
  }
  return o.take();
}

Result<void> write_file(const Database& database, const std::filesystem::path& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return Error{path.string() + ": cannot open for writing"};
  const std::string text = write_string(database);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!out) return Error{path.string() + ": write failed"};
  return {};
}

}  // namespace zeus::dbc
