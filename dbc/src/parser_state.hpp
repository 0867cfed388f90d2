// Internal: what the parser keeps besides the model while reading, for the post-pass
// (multiplexor resolution, attribute semantics) and for positions in validation errors.
#pragma once

#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "scanner.hpp"
#include "zeus/dbc/parser.hpp"

namespace zeus::dbc::detail {

struct SignalSource {
  Position at;
  std::optional<std::uint64_t> simple_mux_value;  // from `mN`
};

struct MessageSource {
  Position at;
  std::vector<SignalSource> signals;
  std::unordered_set<std::string> signal_names;  // duplicate check without a scan per signal
};

struct ParseState {
  ParseOptions options;
  Database db;
  std::vector<MessageSource> sources;  // parallel to db.messages
  std::unordered_map<std::uint32_t, std::size_t> by_dbc_id;
  std::vector<Diagnostic> errors;
  std::vector<Diagnostic> warnings;

  void report(Position at, std::string message, bool fatal_in_strict) {
    Diagnostic d{options.file_name, at.line, at.column, std::move(message)};
    if (fatal_in_strict && options.strict) {
      errors.push_back(std::move(d));
    } else {
      warnings.push_back(std::move(d));
    }
  }
};

// After all statements: resolves `mN` multiplexors, applies GenMsgCycleTime, VFrameFormat and
// GenSigStartValue, and validates (errors in strict mode, warnings otherwise).
void finish_and_validate(ParseState& state);

}  // namespace zeus::dbc::detail
