// Internal: a character scanner for DBC text that tracks line/column and describes what it
// finds, so every syntax error reads "expected X, found Y" at the exact place.
#pragma once

#include <charconv>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace zeus::dbc::detail {

struct Position {
  std::uint32_t line = 1;
  std::uint32_t column = 1;
};

struct SyntaxError {
  Position at;
  std::string message;
};

class Scanner {
 public:
  explicit Scanner(std::string_view text) : text_(text) {}

  bool at_end() { return skip_space(), i_ >= text_.size(); }
  Position position() const { return pos_; }
  std::size_t offset() const { return i_; }

  // Skips spaces, tabs, newlines and `//` comments.
  void skip_space() {
    while (i_ < text_.size()) {
      const char c = text_[i_];
      if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v') {
        advance();
      } else if (c == '/' && i_ + 1 < text_.size() && text_[i_ + 1] == '/') {
        while (i_ < text_.size() && text_[i_] != '\n') advance();
      } else {
        break;
      }
    }
  }

  // Skips spaces and tabs only; true when the line goes on (not at newline or end).
  bool more_on_line() {
    while (i_ < text_.size() && (text_[i_] == ' ' || text_[i_] == '\t' || text_[i_] == '\r')) {
      advance();
    }
    return i_ < text_.size() && text_[i_] != '\n';
  }

  char peek() {
    skip_space();
    return i_ < text_.size() ? text_[i_] : '\0';
  }
  char peek_raw() const { return i_ < text_.size() ? text_[i_] : '\0'; }

  bool accept(char c) {
    if (peek() != c || i_ >= text_.size()) return false;
    advance();
    return true;
  }

  std::optional<SyntaxError> expect(char c) {
    if (accept(c)) return std::nullopt;
    return error(std::string("'") + c + "'");
  }

  static bool ident_start(char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_';
  }
  static bool ident_char(char c) { return ident_start(c) || (c >= '0' && c <= '9'); }

  std::string_view peek_identifier() {
    skip_space();
    std::size_t j = i_;
    if (j >= text_.size() || !ident_start(text_[j])) return {};
    while (j < text_.size() && ident_char(text_[j])) ++j;
    return text_.substr(i_, j - i_);
  }

  // Column where the next token starts.
  std::uint32_t next_column() {
    skip_space();
    return pos_.column;
  }

  std::optional<std::string_view> identifier() {
    const std::string_view id = peek_identifier();
    if (id.empty()) return std::nullopt;
    for (std::size_t k = 0; k < id.size(); ++k) advance();
    return id;
  }

  bool accept_keyword(std::string_view kw) {
    if (peek_identifier() != kw) return false;
    for (std::size_t k = 0; k < kw.size(); ++k) advance();
    return true;
  }

  // A "..." string; `\"` and `\\` are escapes, any other byte (newlines too) is literal.
  std::optional<std::string> string() {
    if (peek() != '"') return std::nullopt;
    advance();
    std::string out;
    while (i_ < text_.size()) {
      const char c = text_[i_];
      if (c == '"') {
        advance();
        return out;
      }
      if (c == '\\' && i_ + 1 < text_.size() && (text_[i_ + 1] == '"' || text_[i_ + 1] == '\\')) {
        advance();
        out.push_back(text_[i_]);
        advance();
        continue;
      }
      out.push_back(c);
      advance();
    }
    return std::nullopt;  // unterminated
  }

  // The text of a number token: [+-]digits[.digits][e[+-]digits], or .digits.
  std::string_view number_text() {
    skip_space();
    std::size_t j = i_;
    if (j < text_.size() && (text_[j] == '-' || text_[j] == '+')) ++j;
    const std::size_t digits_from = j;
    while (j < text_.size() && is_digit(text_[j])) ++j;
    if (j < text_.size() && text_[j] == '.') {
      ++j;
      while (j < text_.size() && is_digit(text_[j])) ++j;
    }
    if (j == digits_from || (j == digits_from + 1 && text_[digits_from] == '.')) return {};
    if (j < text_.size() && (text_[j] == 'e' || text_[j] == 'E')) {
      std::size_t k = j + 1;
      if (k < text_.size() && (text_[k] == '-' || text_[k] == '+')) ++k;
      if (k < text_.size() && is_digit(text_[k])) {
        while (k < text_.size() && is_digit(text_[k])) ++k;
        j = k;
      }
    }
    return text_.substr(i_, j - i_);
  }

  void consume(std::string_view token) {
    for (std::size_t k = 0; k < token.size(); ++k) advance();
  }

  std::optional<double> real() {
    const std::string_view t = number_text();
    if (t.empty()) return std::nullopt;
    std::string_view digits = t;
    if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
    double v = 0;
    auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
    if (ec == std::errc::result_out_of_range) {
      // Accept +-inf-ish overflow as an error rather than a silent infinity.
      return std::nullopt;
    }
    if (ec != std::errc() || end != digits.data() + digits.size()) return std::nullopt;
    consume(t);
    return v;
  }

  // An integer token (no fraction/exponent). Values up to 2^64-1 are accepted and wrap into
  // the int64 bit pattern (DBC ids and raw choices are really bit patterns).
  std::optional<std::int64_t> integer() {
    skip_space();
    std::size_t j = i_;
    bool negative = false;
    if (j < text_.size() && (text_[j] == '-' || text_[j] == '+')) negative = text_[j++] == '-';
    const std::size_t from = j;
    while (j < text_.size() && is_digit(text_[j])) ++j;
    if (j == from) return std::nullopt;
    if (j < text_.size() && (text_[j] == '.' || text_[j] == 'e' || text_[j] == 'E')) {
      return std::nullopt;
    }
    std::uint64_t u = 0;
    auto [end, ec] = std::from_chars(text_.data() + from, text_.data() + j, u);
    if (ec != std::errc()) return std::nullopt;
    if (negative && u > (std::uint64_t{1} << 63)) return std::nullopt;
    consume(text_.substr(i_, j - i_));
    return negative ? static_cast<std::int64_t>(0 - u) : static_cast<std::int64_t>(u);
  }

  // An unsigned integer immediately here (no sign, no skipping): mux ranges "3-5".
  std::optional<std::uint64_t> unsigned_here() {
    std::size_t j = i_;
    while (j < text_.size() && is_digit(text_[j])) ++j;
    if (j == i_) return std::nullopt;
    std::uint64_t u = 0;
    auto [end, ec] = std::from_chars(text_.data() + i_, text_.data() + j, u);
    if (ec != std::errc()) return std::nullopt;
    consume(text_.substr(i_, j - i_));
    return u;
  }
  std::optional<std::uint64_t> unsigned_integer() {
    skip_space();
    return unsigned_here();
  }

  // Describes the next token for "found Y".
  std::string describe_next() {
    skip_space();
    if (i_ >= text_.size()) return "end of file";
    const char c = text_[i_];
    if (c == '"') return "a string";
    std::size_t j = i_;
    if (ident_char(c) || c == '-' || c == '+' || c == '.') {
      ++j;
      while (j < text_.size() && (ident_char(text_[j]) || text_[j] == '.') && j - i_ < 40) ++j;
      return "'" + std::string(text_.substr(i_, j - i_)) + "'";
    }
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7F) {
      char buf[8];
      auto [end, ec] = std::to_chars(buf, buf + sizeof buf, static_cast<unsigned char>(c), 16);
      (void)ec;
      return "byte 0x" + std::string(buf, end);
    }
    return std::string("'") + c + "'";
  }

  SyntaxError error(std::string expected) {
    std::string found = describe_next();
    return {pos_, "expected " + std::move(expected) + ", found " + found};
  }

  // Skips to the start of the next line whose first token begins at column 1 or is indented
  // SG_ (statement recovery for non-strict parsing). Strings are skipped whole.
  void skip_statement() {
    bool in_string = false;
    while (i_ < text_.size()) {
      const char c = text_[i_];
      if (c == '"') in_string = !in_string;
      if (!in_string && c == ';') {
        advance();
        return;
      }
      advance();
      if (!in_string && c == '\n') {
        std::size_t j = i_;
        while (j < text_.size() && (text_[j] == ' ' || text_[j] == '\t')) ++j;
        if (j < text_.size() && ident_start(text_[j])) return;
      }
    }
  }

 private:
  static bool is_digit(char c) { return c >= '0' && c <= '9'; }

  void advance() {
    if (text_[i_] == '\n') {
      ++pos_.line;
      pos_.column = 1;
    } else {
      ++pos_.column;
    }
    ++i_;
  }

  std::string_view text_;
  std::size_t i_ = 0;
  Position pos_;
};

}  // namespace zeus::dbc::detail
