// Text formatting shared by the zeus-dbc subcommands.
#pragma once

#include <string>
#include <string_view>

#include "zeus/dbc/codec.hpp"
#include "zeus/dbc/model.hpp"

namespace zeus::dbc::cli {

struct DecodeStyle {
  bool single_line = false;
  bool decode_choices = true;  // a raw value with a VAL_ label prints the label
};

// Like Python's repr of the value cantools prints: integers for integer-scaled signals,
// shortest round-trip otherwise (always with a '.' or exponent); a choice label quoted.
std::string format_value(const Signal& signal, const DecodedSignal& value,
                         bool decode_choices = true);
std::string format_double(double v);
// A label quoted as Python's repr quotes a string: '...' unless the label holds a ' and no ",
// then "..."; backslashes, the quote in use and control characters escaped. So every label
// reads back to itself (e.g. with ast.literal_eval), a ' inside one included.
std::string quote_label(std::string_view label);
// "MessageName(\n    Sig: value unit,\n ...)" or single line, as `cantools decode` prints.
std::string format_message(const Message& message, const DecodedSignal* values,
                           const DecodeStyle& style);

// The names a user sees: SystemMessageLongSymbol / SystemSignalLongSymbol when the file gives
// one (DBC names are cut to 32 characters), the DBC name otherwise.
std::string_view display_name(const Message& message);
std::string_view display_name(const Signal& signal);

// cantools' --prune: shortens choice labels by the longest common prefix ending in '_' that
// leaves every label an identifier; a single label keeps its last digit-free '_' segments.
void prune_choices(Database& database);

}  // namespace zeus::dbc::cli
