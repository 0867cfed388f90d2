// zeus-dbc: inspect DBC files, decode candump logs, encode frames for cansend, convert to JSON.
#include <CLI/CLI.hpp>
#include <charconv>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "format.hpp"
#include "zeus/dbc/dbc.hpp"

namespace {

using namespace zeus::dbc;

std::optional<Database> load(const std::string& path, bool strict) {
  ParseOptions options;
  options.strict = strict;
  ParseResult result = parse_file(path, options);
  for (const Diagnostic& w : result.warnings) std::cerr << "warning: " << w.to_string() << "\n";
  if (!result) {
    std::cerr << result.error_message() << "\n";
    return std::nullopt;
  }
  return std::move(*result.database);
}

std::string hex_id(const Message& m) {
  char buf[16];
  std::snprintf(buf, sizeof buf, m.extended ? "0x%08x" : "0x%03x", m.id);
  return buf;
}

void dump_mux_tree(const Message& m, const std::string& parent, int depth) {
  for (const Signal& s : m.signals) {
    const bool is_child =
        parent.empty() ? !s.mux.has_value() : (s.mux && s.mux->multiplexor == parent);
    if (!is_child) continue;
    std::cout << std::string(static_cast<std::size_t>(6 + depth * 4), ' ') << "+-- " << s.name;
    if (s.mux && !parent.empty()) {
      std::cout << " [";
      for (std::size_t i = 0; i < s.mux->ranges.size(); ++i) {
        const MuxRange& r = s.mux->ranges[i];
        std::cout << (i ? ", " : "") << r.low;
        if (r.high != r.low) std::cout << "-" << r.high;
      }
      std::cout << "]";
    }
    std::cout << "\n";
    if (s.is_multiplexor) dump_mux_tree(m, s.name, depth + 1);
  }
}

int cmd_dump(const std::string& file, bool strict) {
  auto db = load(file, strict);
  if (!db) return 1;
  std::cout << "================================= Messages =================================\n";
  for (const Message& m : db->messages) {
    std::cout << "\n  " << m.name << "\n    id:         " << hex_id(m)
              << (m.extended ? " (extended)" : "") << (m.fd ? " CAN FD" : "")
              << "\n    length:     " << m.length << " bytes"
              << "\n    sender:     " << m.sender << "\n    cycle time: "
              << (m.cycle_time_ms ? std::to_string(*m.cycle_time_ms) + " ms" : "-") << "\n";
    if (!m.comment.empty()) std::cout << "    comment:    " << m.comment << "\n";
    if (m.integrity) {
      std::cout << "    integrity:  checksum " << m.integrity->checksum_scheme << " in '"
                << m.integrity->checksum_signal << "', counter '" << m.integrity->counter_signal
                << "'\n";
    }
    std::cout << "    signals:\n";
    for (const Signal& s : m.signals) {
      std::cout << "      " << s.name << ": start " << s.start_bit << ", length " << s.length
                << ", " << (s.byte_order == ByteOrder::kBigEndian ? "big" : "little") << " endian, "
                << (s.is_signed ? "signed" : "unsigned")
                << (s.value_type == ValueType::kFloat32   ? ", float"
                    : s.value_type == ValueType::kFloat64 ? ", double"
                                                          : "")
                << ", scale " << cli::format_double(s.factor) << ", offset "
                << cli::format_double(s.offset);
      if (s.has_range()) {
        std::cout << ", range [" << cli::format_double(s.minimum) << ", "
                  << cli::format_double(s.maximum) << "]";
      }
      if (!s.unit.empty()) std::cout << ", unit " << s.unit;
      std::cout << "\n";
      for (const Choice& c : s.choices) {
        std::cout << "          " << c.value << " " << c.label << "\n";
      }
    }
    if (m.plan().multiplexed) {
      std::cout << "    multiplexing:\n      -- {root}\n";
      dump_mux_tree(m, "", 0);
    }
  }
  return 0;
}

int cmd_decode(const std::string& file, const std::string& log, bool single_line, bool strict) {
  auto db = load(file, strict);
  if (!db) return 1;
  std::ifstream file_in;
  std::istream* in = &std::cin;
  if (log != "-") {
    file_in.open(log);
    if (!file_in) {
      std::cerr << log << ": cannot open\n";
      return 1;
    }
    in = &file_in;
  }
  CandumpReader reader(*in, log == "-" ? "<stdin>" : log);
  std::vector<DecodedSignal> values(256);
  std::size_t bad_lines = 0;
  while (true) {
    auto next = reader.next();
    if (!next) break;
    if (!*next) {
      std::cerr << next->error_message() << "\n";
      ++bad_lines;
      continue;
    }
    const CandumpRecord& record = next->value();
    const CanFrame& f = record.frame;
    const std::string text =
        format_candump(record, record.has_stamp ? CandumpFormat::kLog : CandumpFormat::kPlain);
    const Message* m = f.error || f.remote ? nullptr : db->find_message(f.id, f.extended);
    if (m == nullptr) {
      std::cout << text << "\n";
      continue;
    }
    if (values.size() < m->signals.size()) values.resize(m->signals.size());
    decode(*m, f.payload(), values);
    std::cout << text << " ::" << (single_line ? " " : "\n")
              << cli::format_message(*m, values.data(), single_line) << "\n";
  }
  if (bad_lines != 0) {
    std::cerr << bad_lines << " line(s) could not be read\n";
    return 1;
  }
  return 0;
}

std::string frame_text(const CanFrame& f) {
  CandumpRecord r{f, "", false};
  std::string log = format_candump(r, CandumpFormat::kLog);
  // "(0000000000.000000) - ID#DATA" -> "ID#DATA", the cansend syntax.
  return log.substr(log.rfind(' ') + 1);
}

// "SCHEME:CHECKSUM_SIGNAL[:COUNTER_SIGNAL]" or ":COUNTER_SIGNAL" (counter only).
std::optional<IntegritySpec> parse_integrity(const std::string& text) {
  IntegritySpec spec;
  const auto first = text.find(':');
  if (first == std::string::npos) return std::nullopt;
  spec.checksum_scheme = text.substr(0, first);
  const auto second = text.find(':', first + 1);
  if (spec.checksum_scheme.empty()) {
    spec.counter_signal = text.substr(first + 1);
    return spec.counter_signal.empty() ? std::nullopt : std::optional(spec);
  }
  spec.checksum_signal =
      text.substr(first + 1, second == std::string::npos ? std::string::npos : second - first - 1);
  if (second != std::string::npos) spec.counter_signal = text.substr(second + 1);
  return spec;
}

int cmd_encode(const std::string& file, const std::string& message_name,
               const std::vector<std::string>& assignments_text, const EncodeOptions& options,
               bool strict, const std::string& integrity) {
  auto db = load(file, strict);
  if (!db) return 1;
  const Message* m = db->find_message(message_name);
  if (m == nullptr) {
    std::uint32_t id = 0;
    const char* b = message_name.data();
    const char* e = b + message_name.size();
    int base = 10;
    if (message_name.starts_with("0x") || message_name.starts_with("0X")) {
      b += 2;
      base = 16;
    }
    auto [p, ec] = std::from_chars(b, e, id, base);
    if (ec == std::errc() && p == e) m = db->find_message(id);
  }
  if (m == nullptr) {
    std::cerr << file << ": no message named or with id '" << message_name << "'\n";
    return 1;
  }
  if (!integrity.empty()) {
    const auto spec = parse_integrity(integrity);
    if (!spec) {
      std::cerr << "--integrity: expected SCHEME:CHECKSUM_SIGNAL[:COUNTER_SIGNAL] or "
                   ":COUNTER_SIGNAL, found '"
                << integrity << "'\n";
      return 1;
    }
    if (auto r = db->configure_integrity(m->name, *spec); !r) {
      std::cerr << r.error_message() << "\n";
      return 1;
    }
  }
  std::vector<SignalAssignment> assignments;
  for (const std::string& text : assignments_text) {
    const auto eq = text.find('=');
    if (eq == std::string::npos || eq == 0) {
      std::cerr << "expected Signal=value, found '" << text << "'\n";
      return 1;
    }
    const std::string_view name(text.data(), eq);
    const std::string_view value(text.data() + eq + 1, text.size() - eq - 1);
    double number = 0;
    auto [p, ec] = std::from_chars(value.data(), value.data() + value.size(), number);
    if (ec == std::errc() && p == value.data() + value.size()) {
      assignments.push_back({name, number});
    } else {
      assignments.push_back({name, value});  // a choice label
    }
  }
  auto frame = encode_frame(*m, assignments, options);
  if (!frame) {
    std::cerr << frame.error_message() << "\n";
    return 1;
  }
  std::cout << frame_text(*frame) << "\n";
  return 0;
}

nlohmann::json attribute_json(const std::vector<Attribute>& attrs) {
  nlohmann::json j = nlohmann::json::object();
  for (const Attribute& a : attrs) {
    std::visit([&](const auto& v) { j[a.name] = v; }, a.value);
  }
  return j;
}

int cmd_convert(const std::string& file, bool json, bool strict) {
  auto db = load(file, strict);
  if (!db) return 1;
  if (!json) {
    std::cout << write_string(*db);
    return 0;
  }
  nlohmann::json out;
  out["version"] = db->version;
  out["nodes"] = nlohmann::json::array();
  for (const Node& n : db->nodes)
    out["nodes"].push_back({{"name", n.name}, {"comment", n.comment}});
  out["messages"] = nlohmann::json::array();
  for (const Message& m : db->messages) {
    nlohmann::json jm = {{"name", m.name},         {"id", m.id},
                         {"extended", m.extended}, {"fd", m.fd},
                         {"length", m.length},     {"sender", m.sender},
                         {"comment", m.comment},   {"attributes", attribute_json(m.attributes)}};
    if (m.cycle_time_ms) jm["cycle_time_ms"] = *m.cycle_time_ms;
    jm["signals"] = nlohmann::json::array();
    for (const Signal& s : m.signals) {
      nlohmann::json js = {
          {"name", s.name},
          {"start_bit", s.start_bit},
          {"length", s.length},
          {"byte_order", s.byte_order == ByteOrder::kBigEndian ? "big_endian" : "little_endian"},
          {"signed", s.is_signed},
          {"value_type", s.value_type == ValueType::kFloat32   ? "float"
                         : s.value_type == ValueType::kFloat64 ? "double"
                                                               : "integer"},
          {"factor", s.factor},
          {"offset", s.offset},
          {"minimum", s.minimum},
          {"maximum", s.maximum},
          {"unit", s.unit},
          {"receivers", s.receivers},
          {"is_multiplexor", s.is_multiplexor},
          {"comment", s.comment},
          {"attributes", attribute_json(s.attributes)}};
      if (s.mux) {
        nlohmann::json ranges = nlohmann::json::array();
        for (const MuxRange& r : s.mux->ranges) ranges.push_back({r.low, r.high});
        js["multiplexed_by"] = {{"multiplexor", s.mux->multiplexor}, {"ranges", ranges}};
      }
      nlohmann::json choices = nlohmann::json::object();
      for (const Choice& c : s.choices) choices[std::to_string(c.value)] = c.label;
      js["choices"] = choices;
      jm["signals"].push_back(std::move(js));
    }
    out["messages"].push_back(std::move(jm));
  }
  std::cout << out.dump(2) << "\n";
  return 0;
}

}  // namespace

namespace {

int run(int argc, char** argv) {
  CLI::App app{"zeus-dbc: DBC files and candump logs"};
  app.require_subcommand(1);
  bool no_strict = false;
  app.add_flag("--no-strict", no_strict,
               "load the DBC non-strictly (validation problems become warnings)");

  std::string file;
  auto* dump = app.add_subcommand("dump", "list messages, signals, multiplexing, cycle times");
  dump->add_option("FILE", file, "DBC file")->required();

  std::string log = "-";
  bool single_line = false;
  auto* dec = app.add_subcommand("decode", "decode a candump log (any candump format)");
  dec->add_option("FILE", file, "DBC file")->required();
  dec->add_option("LOG", log, "candump log, '-' for stdin")->capture_default_str();
  dec->add_flag("--single-line", single_line, "one line per frame");
  dec->add_flag("--no-strict", no_strict, "load the DBC non-strictly");

  std::string message;
  std::vector<std::string> assignments;
  EncodeOptions options;
  bool no_range_check = false;
  bool strict_encode = false;
  auto* enc = app.add_subcommand("encode", "encode a frame; prints ID#HEX for cansend");
  enc->add_option("FILE", file, "DBC file")->required();
  enc->add_option("MESSAGE", message, "message name or id")->required();
  enc->add_option("SIGNALS", assignments, "Signal=value (physical value or choice name)");
  enc->add_flag("--no-range-check", no_range_check, "allow values outside [min|max]");
  enc->add_flag("--all-signals", strict_encode, "require every present signal to be given");
  enc->add_flag("--padding-ones", options.padding_ones, "unused bits set to 1");
  enc->add_option("--counter", options.counter, "rolling counter value (when configured)");
  std::string integrity;
  enc->add_option("--integrity", integrity,
                  "counter/checksum hooks, SCHEME:CHECKSUM_SIGNAL[:COUNTER_SIGNAL], e.g. "
                  "crc8_j1850:Checksum:Counter");
  enc->add_flag("--no-strict", no_strict, "load the DBC non-strictly");

  bool json = false;
  auto* conv = app.add_subcommand("convert", "write the database as DBC (default) or JSON");
  conv->add_option("FILE", file, "DBC file")->required();
  conv->add_flag("--json", json, "JSON instead of DBC");
  conv->add_flag("--no-strict", no_strict, "load the DBC non-strictly");

  CLI11_PARSE(app, argc, argv);
  const bool strict = !no_strict;
  if (dump->parsed()) return cmd_dump(file, strict);
  if (dec->parsed()) return cmd_decode(file, log, single_line, strict);
  if (enc->parsed()) {
    options.check_range = !no_range_check;
    options.strict = strict_encode;
    return cmd_encode(file, message, assignments, options, strict, integrity);
  }
  if (conv->parsed()) return cmd_convert(file, json, strict);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {  // e.g. std::bad_alloc, I/O stream failures
    std::cerr << "zeus-dbc: " << e.what() << "\n";
    return 1;
  }
}
