// Internal: input text decoding (UTF-8 or Windows-1252 into UTF-8).
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "zeus/dbc/parser.hpp"

namespace zeus::dbc::detail {

// Byte offset of the first invalid UTF-8 sequence, or nullopt when the text is valid.
std::optional<std::size_t> find_invalid_utf8(std::string_view text);
std::string cp1252_to_utf8(std::string_view text);

}  // namespace zeus::dbc::detail
