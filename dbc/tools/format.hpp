// Text formatting shared by the zeus-dbc subcommands.
#pragma once

#include <string>

#include "zeus/dbc/codec.hpp"
#include "zeus/dbc/model.hpp"

namespace zeus::dbc::cli {

// Like Python's repr of the value cantools prints: integers for integer-scaled signals,
// shortest round-trip otherwise (always with a '.' or exponent).
std::string format_value(const Signal& signal, const DecodedSignal& value);
std::string format_double(double v);
// "MessageName(\n    Sig: value unit,\n ...)" or single line, as `cantools decode` prints.
std::string format_message(const Message& message, const DecodedSignal* values, bool single_line);

}  // namespace zeus::dbc::cli
