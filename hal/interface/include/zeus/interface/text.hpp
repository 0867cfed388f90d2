// Strings that came over the wire: read them with a length bound, write them into bounded IDL
// fields, and make them safe to print. Whatever a remote participant sends may be long, may
// hold newlines (a forged log line) or terminal escapes; printable() is the one place that
// turns such text into something a log line or a terminal can show.
#pragma once

#include <cstddef>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>

namespace zeus::interface {

// The text of a string field: a bounded IDL string (char[N+1], read up to N+1 bytes, so an
// unterminated buffer can never be over-read) or an unbounded one (char*, null = "").
template <class Field>
std::string text_of(const Field& field) {
  if constexpr (std::is_array_v<Field>) {
    return std::string(field, ::strnlen(field, std::extent_v<Field>));
  } else {
    return field != nullptr ? std::string(field) : std::string();
  }
}

// Sets a string field: a bounded one gets a truncated, terminated copy; an unbounded one points
// at `text`, which must outlive the write.
template <class Field>
void set_text(Field& field, const std::string& text) {
  if constexpr (std::is_array_v<Field>) {
    constexpr std::size_t capacity = std::extent_v<Field>;
    const std::size_t n = text.size() < capacity - 1 ? text.size() : capacity - 1;
    std::memcpy(field, text.data(), n);
    field[n] = '\0';
  } else {
    field = const_cast<char*>(text.c_str());
  }
}

// `text` for a log line or a terminal: backslash, double quote, control characters (newline,
// escape, ...) and bytes >= 0x7f are written as \\, \", \n, \t, \r, \xNN, so the result is one
// line of printable ASCII that reads back unambiguously. At most `max_bytes` input bytes are
// shown; a longer text ends in "...(N bytes)".
std::string printable(std::string_view text, std::size_t max_bytes = 256);

}  // namespace zeus::interface
