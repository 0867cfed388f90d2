// DBC text -> Database. Errors read `file:line:col: expected X, found Y`; never throws or
// crashes on any input.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "zeus/dbc/model.hpp"

namespace zeus::dbc {

struct Diagnostic {
  std::string file;          // "<string>" for parse_string without a name
  std::uint32_t line = 0;    // 1-based
  std::uint32_t column = 0;  // 1-based, in bytes of the (UTF-8) text
  std::string message;
  std::string to_string() const;  // "file:line:col: message"
};

enum class TextEncoding : std::uint8_t {
  kAuto,    // UTF-8 when valid (BOM skipped), otherwise cp1252
  kUtf8,    // invalid UTF-8 is an error
  kCp1252,  // Windows-1252, converted to UTF-8
};

struct ParseOptions {
  // Strict: validation problems (overlapping signals, a signal outside its message, a
  // multiplexed signal without multiplexor, duplicate names or ids, unknown references) are
  // errors. Non-strict: they become warnings, and a statement that does not parse is skipped
  // (warning) so everything else in the file is still loaded.
  bool strict = true;
  TextEncoding encoding = TextEncoding::kAuto;
  std::string file_name = "<string>";  // used in diagnostics by parse_string
};

struct ParseResult {
  std::optional<Database> database;  // set on success
  std::vector<Diagnostic> errors;    // non-empty on failure
  std::vector<Diagnostic> warnings;

  bool ok() const { return database.has_value(); }
  explicit operator bool() const { return ok(); }
  const Database& value() const { return *database; }
  // All errors, one per line.
  std::string error_message() const;
};

ParseResult parse_string(std::string_view text, const ParseOptions& options = {});
// file_name in options is replaced by the path.
ParseResult parse_file(const std::filesystem::path& path, ParseOptions options = {});

}  // namespace zeus::dbc
