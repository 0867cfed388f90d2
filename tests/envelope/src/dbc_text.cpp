#include "zeus/envelope/dbc_text.hpp"

#include <fmt/format.h>

#include <charconv>
#include <fstream>
#include <sstream>

#include "zeus/envelope/error.hpp"

namespace zeus::envelope {
namespace {

constexpr std::uint32_t kExtendedFlag = 0x80000000U;
constexpr std::uint32_t kExtendedMask = 0x1FFFFFFFU;

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r';
}

// One line, read left to right; every failure names what was expected.
class Cursor {
 public:
  Cursor(std::string_view line, const std::string& source, int line_number)
      : line_(line), source_(source), line_number_(line_number) {}

  void skip_space() {
    while (i_ < line_.size() && is_space(line_[i_])) ++i_;
  }
  bool at_end() {
    skip_space();
    return i_ >= line_.size();
  }
  char peek() {
    skip_space();
    return i_ < line_.size() ? line_[i_] : '\0';
  }
  void expect(char c, std::string_view what) {
    if (peek() != c) fail(what);
    ++i_;
  }
  // A C identifier-like word (DBC names).
  std::string word(std::string_view what) {
    skip_space();
    const std::size_t start = i_;
    while (i_ < line_.size() && !is_space(line_[i_]) && line_[i_] != ':' && line_[i_] != ';') ++i_;
    if (i_ == start) fail(what);
    return std::string(line_.substr(start, i_ - start));
  }
  template <typename T>
  T number(std::string_view what) {
    skip_space();
    T value{};
    const char* begin = line_.data() + i_;
    const char* end = line_.data() + line_.size();
    if (begin < end && *begin == '+') ++begin;  // from_chars takes no '+'
    const auto [ptr, ec] = std::from_chars(begin, end, value);
    if (ec != std::errc() || ptr == begin) fail(what);
    i_ = static_cast<std::size_t>(ptr - line_.data());
    return value;
  }
  std::string_view rest() const { return line_.substr(i_); }
  std::size_t position() {
    skip_space();
    return i_;
  }

  [[noreturn]] void fail(std::string_view what) const { fail_at(i_, what); }
  [[noreturn]] void fail_at(std::size_t at, std::string_view what) const {
    const std::string_view found = line_.substr(at, std::min<std::size_t>(24, line_.size() - at));
    throw InputError(fmt::format("{}:{}:{}: expected {}, found '{}'", source_, line_number_, at + 1,
                                 what, found.empty() ? std::string_view("end of line") : found));
  }

 private:
  std::string_view line_;
  const std::string& source_;
  int line_number_;
  std::size_t i_ = 0;
};

// First token of a line (BO_, SG_, BA_, ...).
std::string_view keyword(std::string_view line) {
  std::size_t i = 0;
  while (i < line.size() && is_space(line[i])) ++i;
  std::size_t j = i;
  while (j < line.size() && !is_space(line[j])) ++j;
  return line.substr(i, j - i);
}

MessageDef parse_message(std::string_view line, const std::string& source, int number) {
  Cursor c(line, source, number);
  c.word("BO_");
  MessageDef m;
  const auto raw_id = c.number<std::uint32_t>("a decimal message id");
  m.extended = (raw_id & kExtendedFlag) != 0;
  m.id = m.extended ? (raw_id & kExtendedMask) : raw_id;
  m.name = c.word("a message name");
  c.expect(':', "':' after the message name");
  const std::size_t at = c.position();
  m.length = c.number<int>("the message length");
  if (m.length < 0 || m.length > 64) c.fail_at(at, "a message length 0..64");
  m.line = number;
  return m;
}

SignalDef parse_signal(std::string_view line, const std::string& source, int number) {
  Cursor c(line, source, number);
  c.word("SG_");
  SignalDef s;
  s.name = c.word("a signal name");
  if (c.peek() != ':') c.word("a multiplexer indicator");  // M, m3, m3M: layout is the same
  c.expect(':', "':' after the signal name");
  s.bits.start = c.number<int>("the start bit");
  c.expect('|', "'|' between start bit and length");
  const std::size_t at = c.position();
  s.bits.length = c.number<int>("the signal length");
  if (s.bits.length < 1 || s.bits.length > 64) c.fail_at(at, "a signal length 1..64");
  c.expect('@', "'@' and the byte order");
  const char order = c.peek();
  if (order != '0' && order != '1') c.fail("byte order 0 (Motorola) or 1 (Intel)");
  c.expect(order, "byte order");
  s.bits.intel = order == '1';
  const char sign = c.peek();
  if (sign != '+' && sign != '-') c.fail("'+' (unsigned) or '-' (signed)");
  c.expect(sign, "sign");
  s.bits.is_signed = sign == '-';
  c.expect('(', "'(' and the factor");
  s.factor = c.number<double>("the factor");
  c.expect(',', "',' between factor and offset");
  s.offset = c.number<double>("the offset");
  c.expect(')', "')' after the offset");
  c.expect('[', "'[' and the minimum");
  s.minimum = c.number<double>("the minimum");
  c.expect('|', "'|' between minimum and maximum");
  s.maximum = c.number<double>("the maximum");
  c.expect(']', "']' after the maximum");
  s.line = number;
  return s;
}

// BA_ "GenMsgCycleTime" BO_ <id> <ms>;  (other attributes are not needed)
void parse_attribute(std::string_view line, const std::string& source, int number,
                     std::vector<MessageDef>& messages) {
  constexpr std::string_view kName = "\"GenMsgCycleTime\"";
  Cursor c(line, source, number);
  c.word("BA_");
  c.skip_space();
  if (!c.rest().starts_with(kName)) return;
  c.word("the attribute name");
  if (c.word("BO_") != "BO_") return;
  const auto raw_id = c.number<std::uint32_t>("a decimal message id");
  const double ms = c.number<double>("a cycle time in ms");
  const bool extended = (raw_id & kExtendedFlag) != 0;
  const std::uint32_t id = extended ? (raw_id & kExtendedMask) : raw_id;
  for (auto& m : messages) {
    if (m.id == id && m.extended == extended) m.cycle_ms = ms;
  }
}

// Quotes opened and not closed on this line (CM_ strings may span lines).
bool toggles_string(std::string_view line, bool in_string) {
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (in_string && line[i] == '\\') {
      ++i;
    } else if (line[i] == '"') {
      in_string = !in_string;
    }
  }
  return in_string;
}

}  // namespace

const SignalDef* MessageDef::signal(std::string_view signal_name) const {
  for (const auto& s : signals) {
    if (s.name == signal_name) return &s;
  }
  return nullptr;
}

const MessageDef* DbcText::find(std::string_view name) const {
  for (const auto& m : messages) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

DbcText parse_dbc_text(std::string_view text, const std::string& source) {
  DbcText dbc;
  dbc.source = source;
  bool in_string = false;
  int number = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t eol = std::min(text.find('\n', pos), text.size());
    const std::string_view line = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++number;
    const bool starts_in_string = in_string;
    in_string = toggles_string(line, in_string);
    if (starts_in_string) continue;  // the rest of a multi-line comment
    const std::string_view key = keyword(line);
    if (key == "BO_") {
      dbc.messages.push_back(parse_message(line, source, number));
    } else if (key == "SG_") {
      if (dbc.messages.empty()) {
        throw InputError(fmt::format("{}:{}: SG_ before any BO_", source, number));
      }
      dbc.messages.back().signals.push_back(parse_signal(line, source, number));
    } else if (key == "BA_") {
      parse_attribute(line, source, number, dbc.messages);
    }
  }
  return dbc;
}

DbcText read_dbc_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open the DBC file", path.string()));
  std::stringstream text;
  text << in.rdbuf();
  return parse_dbc_text(text.str(), path.string());
}

}  // namespace zeus::envelope
