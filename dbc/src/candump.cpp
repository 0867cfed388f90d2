// candump text formats <-> CanFrame. Times are kept as integer nanoseconds end to end (text
// carries microseconds), never through a double.
#include "zeus/dbc/candump.hpp"

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <istream>
#include <ostream>

namespace zeus::dbc {
namespace {

constexpr std::uint32_t kErrFlag = 0x20000000U;  // CAN_ERR_FLAG in the 32-bit id word

struct LineError {
  std::size_t column;  // 1-based
  std::string message;
};

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r';
}

std::string describe(std::string_view rest) {
  if (rest.empty()) return "end of line";
  std::size_t n = 0;
  while (n < rest.size() && n < 24 && !is_space(rest[n])) ++n;
  if (n == 0) n = 1;
  std::string out(1, '\'');
  out.append(rest.data(), n);
  out.push_back('\'');
  return out;
}

// Days since 1970-01-01 of a proleptic Gregorian date, and back.
std::int64_t days_from_civil(std::int64_t y, unsigned m, unsigned d) {
  using namespace std::chrono;
  return sys_days{year{static_cast<int>(y)} / month{m} / day{d}}.time_since_epoch().count();
}

void civil_from_days(std::int64_t z, std::int64_t& y, unsigned& m, unsigned& d) {
  using namespace std::chrono;
  const year_month_day date{sys_days{days{z}}};
  y = static_cast<int>(date.year());
  m = static_cast<unsigned>(date.month());
  d = static_cast<unsigned>(date.day());
}

class LineParser {
 public:
  explicit LineParser(std::string_view line) : line_(line) {}

  std::optional<LineError> parse(CandumpRecord& out) {
    skip_space();
    if (peek() == '(') {
      if (auto e = timestamp(out)) return e;
      out.has_stamp = true;
      skip_space();
    }
    // First token: an interface name, or directly `ID#data`.
    const std::size_t token_start = i_;
    while (i_ < line_.size() && !is_space(line_[i_])) ++i_;
    std::string_view token = line_.substr(token_start, i_ - token_start);
    if (token.empty()) return error("an interface name or a frame");
    if (token.find('#') != std::string_view::npos) {
      i_ = token_start;
      return compact_frame(out.frame);
    }
    out.interface = std::string(token);
    skip_space();
    const std::size_t frame_start = i_;
    while (i_ < line_.size() && !is_space(line_[i_])) ++i_;
    token = line_.substr(frame_start, i_ - frame_start);
    i_ = frame_start;
    if (token.find('#') != std::string_view::npos) return compact_frame(out.frame);
    return spaced_frame(out.frame);
  }

 private:
  char peek() const { return i_ < line_.size() ? line_[i_] : '\0'; }
  void skip_space() {
    while (i_ < line_.size() && is_space(line_[i_])) ++i_;
  }
  LineError error(std::string_view expected) const {
    // Appended piecewise: g++ 12 -O3 reports a false -Wrestrict on chained operator+.
    std::string message = "expected ";
    message.append(expected);
    message.append(", found ");
    message.append(describe(line_.substr(i_)));
    return {i_ + 1, std::move(message)};
  }

  std::optional<std::uint64_t> digits(std::size_t min_count, std::size_t max_count,
                                      std::size_t* count = nullptr) {
    std::uint64_t v = 0;
    std::size_t n = 0;
    while (i_ < line_.size() && n < max_count && line_[i_] >= '0' && line_[i_] <= '9') {
      v = v * 10 + static_cast<std::uint64_t>(line_[i_] - '0');
      ++i_;
      ++n;
    }
    if (count != nullptr) *count = n;
    if (n < min_count) return std::nullopt;
    return v;
  }

  std::optional<LineError> expect(char c, const char* what) {
    if (peek() != c) return error(what);
    ++i_;
    return std::nullopt;
  }

  // "(seconds.fraction)" or "(YYYY-MM-DD HH:MM:SS.fraction)".
  std::optional<LineError> timestamp(CandumpRecord& out) {
    ++i_;  // '('
    const std::size_t start = i_;
    auto first = digits(1, 18);
    if (!first) return error("a timestamp");
    std::int64_t seconds = 0;
    if (peek() == '-' && i_ - start == 4) {
      // Unix time: the -L form writes it back as seconds, which cannot be negative.
      if (*first < 1970) {
        return LineError{start + 1, "year " + std::to_string(*first) +
                                        " is before 1970 (candump stamps are Unix time)"};
      }
      ++i_;
      auto month = digits(2, 2);
      if (!month || *month < 1 || *month > 12) return error("a month 01..12");
      if (auto e = expect('-', "'-'")) return e;
      auto day = digits(2, 2);
      if (!day || *day < 1 || *day > 31) return error("a day 01..31");
      if (auto e = expect(' ', "' '")) return e;
      auto hour = digits(2, 2);
      if (!hour || *hour > 23) return error("an hour 00..23");
      if (auto e = expect(':', "':'")) return e;
      auto minute = digits(2, 2);
      if (!minute || *minute > 59) return error("minutes 00..59");
      if (auto e = expect(':', "':'")) return e;
      auto second = digits(2, 2);
      if (!second || *second > 60) return error("seconds 00..60");
      seconds = days_from_civil(static_cast<std::int64_t>(*first), static_cast<unsigned>(*month),
                                static_cast<unsigned>(*day)) *
                    86400 +
                static_cast<std::int64_t>(*hour * 3600 + *minute * 60 + *second);
    } else {
      seconds = static_cast<std::int64_t>(*first);
    }
    std::int64_t nanos = 0;
    if (peek() == '.') {
      ++i_;
      std::size_t n = 0;
      auto frac = digits(1, 9, &n);
      if (!frac) return error("fractional seconds");
      nanos = static_cast<std::int64_t>(*frac);
      for (std::size_t k = n; k < 9; ++k) nanos *= 10;
      while (peek() >= '0' && peek() <= '9') ++i_;  // beyond ns: dropped
    }
    if (auto e = expect(')', "')'")) return e;
    // Nanoseconds in int64 reach year 2262; anything beyond is not a real capture.
    constexpr std::int64_t kMaxSeconds = INT64_MAX / 1000000000LL - 1;
    if (seconds > kMaxSeconds) {
      return LineError{start + 1, "timestamp " + std::to_string(seconds) +
                                      " s is out of range (at most " + std::to_string(kMaxSeconds) +
                                      " s)"};
    }
    out.frame.stamp_ns = seconds * 1000000000LL + nanos;
    return std::nullopt;
  }

  // Hex id of 3 (standard) or 8 (extended / error frame) digits, ending at `end`.
  std::optional<LineError> identifier(CanFrame& f, char end) {
    const std::size_t start = i_;
    std::uint32_t v = 0;
    while (i_ < line_.size() && hex_value(line_[i_]) >= 0) {
      if (i_ - start >= 8) return error("at most 8 hex digits of CAN id");
      v = (v << 4) | static_cast<std::uint32_t>(hex_value(line_[i_]));
      ++i_;
    }
    const std::size_t n = i_ - start;
    if (n == 0) return error("a hex CAN id");
    if (end == '#' ? peek() != '#' : !is_space(peek())) {
      return error(end == '#' ? "'#' after the CAN id" : "a space after the CAN id");
    }
    if (n <= 3) {
      if (v > CanFrame::kMaxStandardId) {
        i_ = start;
        return error("a standard id up to 7FF");
      }
      f.id = v;
      return std::nullopt;
    }
    if (n != 8) {
      i_ = start;
      return error("a CAN id of 3 (standard) or 8 (extended) hex digits");
    }
    if ((v & kErrFlag) != 0) {
      f.error = true;
      f.id = v & CanFrame::kMaxExtendedId;
      return std::nullopt;
    }
    if (v > CanFrame::kMaxExtendedId) {
      i_ = start;
      return error("an extended id up to 1FFFFFFF");
    }
    f.id = v;
    f.extended = true;
    return std::nullopt;
  }

  // `ID#11223344`, `ID#R`, `ID#R3`, `ID##1112233`, bytes optionally separated by '.'.
  std::optional<LineError> compact_frame(CanFrame& f) {
    if (auto e = identifier(f, '#')) return e;
    ++i_;  // '#'
    std::size_t max_len = CanFrame::kMaxClassicLen;
    if (peek() == '#') {
      ++i_;
      const int flags = hex_value(peek());
      if (flags < 0) return error("a CAN FD flags hex digit after '##'");
      ++i_;
      f.fd = true;
      f.brs = (flags & 1) != 0;
      f.esi = (flags & 2) != 0;
      max_len = CanFrame::kMaxFdLen;
    } else if (peek() == 'R' || peek() == 'r') {
      ++i_;
      f.remote = true;
      if (peek() >= '0' && peek() <= '8') {
        f.len = static_cast<std::uint8_t>(peek() - '0');
        ++i_;
      }
      return trailing();
    }
    std::size_t len = 0;
    while (i_ < line_.size() && !is_space(line_[i_])) {
      if (line_[i_] == '.') {
        ++i_;
        continue;
      }
      const int hi = hex_value(line_[i_]);
      const int lo = i_ + 1 < line_.size() ? hex_value(line_[i_ + 1]) : -1;
      if (hi < 0 || lo < 0) return error("two hex digits per data byte");
      if (len >= max_len) {
        return error(f.fd ? "at most 64 data bytes" : "at most 8 data bytes (use ## for CAN FD)");
      }
      f.data[len++] = static_cast<std::uint8_t>((hi << 4) | lo);
      i_ += 2;
    }
    if (f.fd && !is_valid_fd_len(len)) {
      return LineError{i_ + 1, "CAN FD length " + std::to_string(len) +
                                   " is not one of 0-8, 12, 16, 20, 24, 32, 48, 64"};
    }
    f.len = static_cast<std::uint8_t>(len);
    return trailing();
  }

  // candump -L may append a direction flag (" R" / " T"); anything else is an error.
  std::optional<LineError> trailing() {
    skip_space();
    if (i_ < line_.size() && (line_.substr(i_) == "R" || line_.substr(i_) == "T")) return {};
    if (i_ < line_.size()) return error("end of line");
    return std::nullopt;
  }

  // `ID   [8]  80 4A ...`, `ID  [12]  ...` (FD), `ID   [0]  remote request`; text after the
  // bytes (candump -a ASCII, ERRORFRAME details) is ignored, a data byte beyond [DLC] is not.
  std::optional<LineError> spaced_frame(CanFrame& f) {
    if (auto e = identifier(f, ' ')) return e;
    skip_space();
    if (auto e = expect('[', "'[' and the payload length")) return e;
    std::size_t ndigits = 0;
    const std::size_t len_at = i_;
    auto len = digits(1, 2, &ndigits);
    if (!len) return error("a payload length");
    if (auto e = expect(']', "']'")) return e;
    // candump prints FD lengths with two digits ("[08]", "[12]").
    f.fd = ndigits == 2 || *len > 8;
    if (*len > (f.fd ? CanFrame::kMaxFdLen : CanFrame::kMaxClassicLen) ||
        (f.fd && !is_valid_fd_len(*len))) {
      return LineError{len_at + 1, "payload length " + std::to_string(*len) + " is not valid"};
    }
    f.len = static_cast<std::uint8_t>(*len);
    skip_space();
    if (line_.substr(i_).starts_with("remote request")) {
      if (f.fd) return LineError{len_at + 1, "a CAN FD frame cannot be a remote request"};
      f.remote = true;
      return std::nullopt;
    }
    for (std::size_t k = 0; k < f.len; ++k) {
      skip_space();
      const int hi = hex_value(peek());
      const int lo = i_ + 1 < line_.size() ? hex_value(line_[i_ + 1]) : -1;
      if (hi < 0 || lo < 0) {
        const std::string what = "data byte " + std::to_string(k + 1) + " of " +
                                 std::to_string(static_cast<unsigned>(f.len));
        return error(what);
      }
      f.data[k] = static_cast<std::uint8_t>((hi << 4) | lo);
      i_ += 2;
      if (i_ < line_.size() && !is_space(line_[i_])) return error("a space between data bytes");
    }
    skip_space();
    // What may follow the bytes: candump -a's quoted ASCII and the ERRORFRAME notes. A further
    // hex byte means the [DLC] and the data disagree: an error, not bytes to drop.
    const std::string_view rest = line_.substr(i_);
    if (rest.size() >= 2 && hex_value(rest[0]) >= 0 && hex_value(rest[1]) >= 0 &&
        (rest.size() == 2 || is_space(rest[2]))) {
      const std::string what = "end of the " + std::to_string(static_cast<unsigned>(f.len)) +
                               " data bytes of [" + std::to_string(static_cast<unsigned>(f.len)) +
                               "]";
      return error(what);
    }
    return std::nullopt;
  }

  std::string_view line_;
  std::size_t i_ = 0;
};

void append_hex(std::string& out, std::uint64_t v, int digits) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  for (int k = digits - 1; k >= 0; --k) out.push_back(kHex[(v >> (4 * k)) & 0xF]);
}

std::string id_text(const CanFrame& f) {
  std::string s;
  if (f.error) {
    append_hex(s, (f.id & CanFrame::kMaxExtendedId) | kErrFlag, 8);
  } else if (f.extended) {
    append_hex(s, f.id & CanFrame::kMaxExtendedId, 8);
  } else {
    append_hex(s, f.id & CanFrame::kMaxStandardId, 3);
  }
  return s;
}

std::string seconds_text(std::int64_t ns, int int_digits) {
  const bool negative = ns < 0;
  const std::uint64_t mag =
      negative ? 0 - static_cast<std::uint64_t>(ns) : static_cast<std::uint64_t>(ns);
  char buf[48];
  std::snprintf(buf, sizeof buf, "%s%0*llu.%06llu", negative ? "-" : "", int_digits,
                static_cast<unsigned long long>(mag / 1000000000ULL),
                static_cast<unsigned long long>((mag % 1000000000ULL) / 1000ULL));
  return buf;
}

std::string date_text(std::int64_t ns) {
  std::int64_t secs = ns / 1000000000LL;
  std::int64_t frac = ns % 1000000000LL;
  if (frac < 0) {
    frac += 1000000000LL;
    --secs;
  }
  std::int64_t days = secs / 86400;
  std::int64_t rem = secs % 86400;
  if (rem < 0) {
    rem += 86400;
    --days;
  }
  std::int64_t y = 0;
  unsigned m = 0, d = 0;
  civil_from_days(days, y, m, d);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04lld-%02u-%02u %02lld:%02lld:%02lld.%06lld",
                static_cast<long long>(y), m, d, static_cast<long long>(rem / 3600),
                static_cast<long long>((rem / 60) % 60), static_cast<long long>(rem % 60),
                static_cast<long long>(frac / 1000));
  return buf;
}

// Joins pieces with append (g++ 12 -O3 reports a false -Wrestrict on "literal" + string&&).
std::string concat(std::initializer_list<std::string_view> parts) {
  std::string out;
  for (std::string_view p : parts) out.append(p);
  return out;
}

std::string spaced_body(const CandumpRecord& r) {
  const CanFrame& f = r.frame;
  std::string s =
      concat({"  ", r.interface.empty() ? std::string_view("-") : r.interface, "  ", id_text(f)});
  char len[16];
  if (f.fd) {
    std::snprintf(len, sizeof len, "  [%02u]", static_cast<unsigned>(f.len));
  } else {
    std::snprintf(len, sizeof len, "   [%u]", static_cast<unsigned>(f.len));
  }
  s += len;
  if (f.remote) return s + "  remote request";
  s += ' ';
  for (std::size_t i = 0; i < f.len && i < CanFrame::kMaxFdLen; ++i) {
    s += ' ';
    append_hex(s, f.data[i], 2);
  }
  if (f.error) s += "   ERRORFRAME";
  return s;
}

std::string compact_body(const CanFrame& f) {
  std::string s = id_text(f);
  s += '#';
  if (f.remote) {
    s += 'R';
    if (f.len != 0) s += static_cast<char>('0' + (f.len > 8 ? 8 : f.len));
    return s;
  }
  if (f.fd) {
    s += '#';
    append_hex(s, (f.brs ? 1U : 0U) | (f.esi ? 2U : 0U), 1);
  }
  for (std::size_t i = 0; i < f.len && i < CanFrame::kMaxFdLen; ++i) append_hex(s, f.data[i], 2);
  return s;
}

}  // namespace

bool is_candump_skippable(std::string_view line) {
  std::size_t i = 0;
  while (i < line.size() && (is_space(line[i]) || line[i] == '\n')) ++i;
  return i == line.size() || line[i] == '#';
}

Result<CandumpRecord> parse_candump_line(std::string_view line) {
  CandumpRecord record;
  LineParser parser(line);
  if (auto e = parser.parse(record)) {
    return Error{"col " + std::to_string(e->column) + ": " + e->message};
  }
  return record;
}

CandumpReader::CandumpReader(std::istream& in, std::string source_name)
    : in_(in), source_name_(std::move(source_name)) {}

std::optional<Result<CandumpRecord>> CandumpReader::next() {
  while (std::getline(in_, line_)) {
    ++line_number_;
    if (line_number_ == 1 && line_.starts_with("\xEF\xBB\xBF")) line_.erase(0, 3);  // UTF-8 BOM
    if (!line_.empty() && line_.back() == '\r') line_.pop_back();
    if (is_candump_skippable(line_)) continue;
    CandumpRecord record;
    LineParser parser(line_);
    if (auto e = parser.parse(record)) {
      return Result<CandumpRecord>(Error{source_name_ + ":" + std::to_string(line_number_) + ":" +
                                         std::to_string(e->column) + ": " + e->message});
    }
    return Result<CandumpRecord>(std::move(record));
  }
  return std::nullopt;
}

std::string format_candump(const CandumpRecord& record, CandumpFormat format,
                           std::int64_t reference_stamp_ns) {
  const std::int64_t stamp = record.frame.stamp_ns;
  const std::string_view interface =
      record.interface.empty() ? std::string_view("-") : std::string_view(record.interface);
  switch (format) {
    case CandumpFormat::kLog:
      return concat(
          {"(", seconds_text(stamp, 10), ") ", interface, " ", compact_body(record.frame)});
    case CandumpFormat::kPlain:
      return spaced_body(record);
    case CandumpFormat::kAbsolute:
      return concat({"(", seconds_text(stamp, 10), ")", spaced_body(record)});
    case CandumpFormat::kZero:
    case CandumpFormat::kDelta:
      return concat({"(", seconds_text(stamp - reference_stamp_ns, 3), ")", spaced_body(record)});
    case CandumpFormat::kDate:
      return concat({"(", date_text(stamp), ")", spaced_body(record)});
  }
  return {};
}

CandumpWriter::CandumpWriter(std::ostream& out, CandumpFormat format)
    : out_(out), format_(format) {}

void CandumpWriter::write(const CandumpRecord& record) {
  const std::int64_t stamp = record.frame.stamp_ns;
  if (!first_stamp_ns_) first_stamp_ns_ = stamp;
  std::int64_t reference = 0;
  if (format_ == CandumpFormat::kZero) reference = *first_stamp_ns_;
  if (format_ == CandumpFormat::kDelta) reference = previous_stamp_ns_.value_or(stamp);
  previous_stamp_ns_ = stamp;
  out_ << format_candump(record, format_, reference) << '\n';
}

void CandumpWriter::write(const CanFrame& frame, std::string_view interface) {
  write(CandumpRecord{frame, std::string(interface), true});
}

}  // namespace zeus::dbc
