// zeus-dbc: inspect DBC files, decode candump logs, encode frames for cansend, convert to JSON.
#include <CLI/CLI.hpp>
#include <charconv>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <unordered_map>

#include "format.hpp"
#include "zeus/dbc/dbc.hpp"
#include "zeus/hal/cli_tool.hpp"
#include "zeus/hal/progress.hpp"

namespace {

using namespace zeus::dbc;

struct LoadOptions {
  bool strict = true;
  TextEncoding encoding = TextEncoding::kAuto;
  bool prune = false;
};

std::optional<Database> load(const std::string& path, const LoadOptions& load_options) {
  ParseOptions options;
  options.strict = load_options.strict;
  options.encoding = load_options.encoding;
  ParseResult result = parse_file(path, options);
  for (const Diagnostic& w : result.warnings) std::cerr << "warning: " << w.to_string() << "\n";
  if (!result) {
    std::cerr << result.error_message() << "\n";
    return std::nullopt;
  }
  if (load_options.prune) cli::prune_choices(*result.database);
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
    std::cout << std::string(static_cast<std::size_t>(6 + depth * 4), ' ') << "+-- "
              << cli::display_name(s);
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

int cmd_dump(const std::string& file, const LoadOptions& load_options) {
  auto db = load(file, load_options);
  if (!db) return 1;
  std::cout << "================================= Messages =================================\n";
  for (const Message& m : db->messages) {
    std::cout << "\n  " << cli::display_name(m) << "\n    id:         " << hex_id(m)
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
      std::cout << "      " << cli::display_name(s) << ": start " << s.start_bit << ", length "
                << s.length << ", " << (s.byte_order == ByteOrder::kBigEndian ? "big" : "little")
                << " endian, " << (s.is_signed ? "signed" : "unsigned")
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
        std::cout << "          " << c.value << " " << cli::quote_label(c.label) << "\n";
      }
    }
    if (m.plan().multiplexed) {
      std::cout << "    multiplexing:\n      -- {root}\n";
      dump_mux_tree(m, "", 0);
    }
  }
  return 0;
}

struct DecodeOptions {
  std::string log = "-";
  cli::DecodeStyle style;
  std::optional<std::uint32_t> frame_id_mask;
  bool verbatim = false;  // print each input line as read instead of re-formatted
};

// Frame lookup with cantools' --frame-id-mask: only the masked id bits are compared; of two
// messages with equal masked ids the later one wins (cantools warns and overwrites too).
class MessageLookup {
 public:
  MessageLookup(const Database& db, std::optional<std::uint32_t> mask) : db_(db), mask_(mask) {
    if (!mask_) return;
    for (const Message& m : db.messages) {
      const auto [it, fresh] = masked_.insert_or_assign(key(m.id, m.extended), &m);
      (void)it;
      if (!fresh) {
        std::cerr << "warning: messages share the masked frame id " << hex(m.id & *mask_) << "; '"
                  << cli::display_name(m) << "' is used\n";
      }
    }
  }
  const Message* find(std::uint32_t id, bool extended) const {
    if (!mask_) return db_.find_message(id, extended);
    const auto it = masked_.find(key(id, extended));
    return it == masked_.end() ? nullptr : it->second;
  }

 private:
  std::uint64_t key(std::uint32_t id, bool extended) const {
    return (std::uint64_t{id & *mask_} << 1) | (extended ? 1U : 0U);
  }
  static std::string hex(std::uint32_t v) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "0x%x", v);
    return buf;
  }
  const Database& db_;
  std::optional<std::uint32_t> mask_;
  std::unordered_map<std::uint64_t, const Message*> masked_;
};

int cmd_decode(const std::string& file, const DecodeOptions& options,
               const LoadOptions& load_options) {
  auto db = load(file, load_options);
  if (!db) return 1;
  const std::string& log = options.log;
  std::ifstream file_in;
  std::istream* in = &std::cin;
  if (log != "-") {
    if (auto opened = open_text_file(log, file_in); !opened) {
      std::cerr << opened.error_message() << "\n";
      return 1;
    }
    in = &file_in;
  }
  const MessageLookup lookup(*db, options.frame_id_mask);
  zeus::hal::Progress progress(log == "-" ? std::string() : log, 4096);
  CandumpReader reader(*in, log == "-" ? "<stdin>" : log);
  std::vector<DecodedSignal> values(256);
  std::size_t bad_lines = 0;
  const bool single_line = options.style.single_line;
  while (true) {
    std::optional<Result<CandumpRecord>> next;
    try {
      next = reader.next();
    } catch (const std::ios_base::failure& failure) {
      progress.clear();
      std::cerr << describe_read_failure(log, failure) << "\n";
      return 1;
    }
    if (!next) break;
    progress.update(file_in);
    if (!*next) {
      progress.clear();
      std::cerr << next->error_message() << "\n";
      ++bad_lines;
      continue;
    }
    const CandumpRecord& record = next->value();
    const CanFrame& f = record.frame;
    const std::string text = options.verbatim
                                 ? reader.line()
                                 : format_candump(record, record.has_stamp ? CandumpFormat::kLog
                                                                           : CandumpFormat::kPlain);
    const Message* m = f.error || f.remote ? nullptr : lookup.find(f.id, f.extended);
    if (m == nullptr) {
      std::cout << text << "\n";
      continue;
    }
    if (values.size() < m->signals.size()) values.resize(m->signals.size());
    decode(*m, f.payload(), values);
    std::cout << text << " ::" << (single_line ? " " : "\n")
              << cli::format_message(*m, values.data(), options.style) << "\n";
  }
  progress.clear();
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
               const LoadOptions& load_options, const std::string& integrity) {
  auto db = load(file, load_options);
  if (!db) return 1;
  const Message* m = db->find_message(message_name);
  for (const Message& candidate : db->messages) {
    if (m == nullptr && cli::display_name(candidate) == message_name) m = &candidate;
  }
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
    std::string_view name(text.data(), eq);
    for (const Signal& sig : m->signals) {
      if (cli::display_name(sig) == name) name = sig.name;  // a long name given for it
    }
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

int cmd_convert(const std::string& file, bool json, const LoadOptions& load_options) {
  auto db = load(file, load_options);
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
    nlohmann::json jm = {
        {"name", cli::display_name(m)}, {"id", m.id},
        {"extended", m.extended},       {"fd", m.fd},
        {"length", m.length},           {"sender", m.sender},
        {"comment", m.comment},         {"attributes", attribute_json(m.attributes)}};
    if (m.cycle_time_ms) jm["cycle_time_ms"] = *m.cycle_time_ms;
    if (cli::display_name(m) != m.name) jm["dbc_name"] = m.name;
    jm["signals"] = nlohmann::json::array();
    for (const Signal& s : m.signals) {
      nlohmann::json js = {
          {"name", cli::display_name(s)},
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
      if (cli::display_name(s) != s.name) js["dbc_name"] = s.name;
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

constexpr const char* kExamples = R"(Examples:
  candump -L can0 | zeus-dbc decode car.dbc
  zeus-dbc decode --single-line -c car.dbc drive.log
  zeus-dbc encode car.dbc SteeringCmd Angle=0.1 Enable=1
  zeus-dbc --no-strict dump car.dbc
Exit status: 0 ok, 1 data errors (bad DBC, unreadable log lines), 2 usage errors.
)";

int run(int argc, char** argv) {
  CLI::App app{"zeus-dbc: DBC files and candump logs"};
  zeus::hal::cli::describe(app, "zeus-dbc", ZEUS_VERSION, kExamples);
  app.require_subcommand(1);
  LoadOptions load_options;
  bool no_strict = false;
  std::string encoding = "auto";
  const std::map<std::string, TextEncoding> encodings = {{"auto", TextEncoding::kAuto},
                                                         {"utf-8", TextEncoding::kUtf8},
                                                         {"utf8", TextEncoding::kUtf8},
                                                         {"cp1252", TextEncoding::kCp1252},
                                                         {"windows-1252", TextEncoding::kCp1252}};
  // Loading options are taken before the subcommand and after it alike.
  const auto add_load_options = [&](CLI::App* on) {
    on->add_flag("--no-strict", no_strict,
                 "load the DBC non-strictly (validation problems become warnings)");
    on->add_option("-e,--encoding", encoding, "DBC text encoding: auto, utf-8 or cp1252")
        ->check(CLI::IsMember(encodings));
    on->add_flag("--prune", load_options.prune,
                 "shorten choice labels by their common prefix (as cantools --prune)");
  };
  add_load_options(&app);

  std::string file;
  auto* dump = app.add_subcommand("dump", "list messages, signals, multiplexing, cycle times");
  dump->add_option("FILE", file, "DBC file")->required();
  add_load_options(dump);

  DecodeOptions decode_options;
  auto* dec = app.add_subcommand("decode", "decode a candump log (any candump format)");
  dec->add_option("FILE", file, "DBC file")->required();
  dec->add_option("LOG", decode_options.log, "candump log, '-' for stdin")->capture_default_str();
  dec->add_flag("-s,--single-line", decode_options.style.single_line, "one line per frame");
  bool no_decode_choices = false;
  dec->add_flag("-c,--no-decode-choices", no_decode_choices, "print values, not their VAL_ labels");
  dec->add_option("-m,--frame-id-mask", decode_options.frame_id_mask,
                  "compare only these frame id bits to find the message, e.g. 0x1FFFFF00");
  dec->add_flag("--verbatim", decode_options.verbatim,
                "print each input line as read (default: re-formatted, stamps normalised)");
  add_load_options(dec);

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
  add_load_options(enc);

  bool json = false;
  auto* conv = app.add_subcommand("convert", "write the database as DBC (default) or JSON");
  conv->add_option("FILE", file, "DBC file")->required();
  conv->add_flag("--json", json, "JSON instead of DBC");
  add_load_options(conv);

  if (const auto status = zeus::hal::cli::parse(app, argc, argv)) return *status;
  load_options.strict = !no_strict;
  load_options.encoding = encodings.at(encoding);
  decode_options.style.decode_choices = !no_decode_choices;
  if (dump->parsed()) return cmd_dump(file, load_options);
  if (dec->parsed()) return cmd_decode(file, decode_options, load_options);
  if (enc->parsed()) {
    options.check_range = !no_range_check;
    options.strict = strict_encode;
    return cmd_encode(file, message, assignments, options, load_options, integrity);
  }
  if (conv->parsed()) return cmd_convert(file, json, load_options);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  return zeus::hal::cli::main_of("zeus-dbc", [&] { return run(argc, argv); });
}
