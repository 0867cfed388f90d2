// libFuzzer: the DBC parser must never crash, and whatever it accepts must survive the writer
// unchanged and decode any payload without reading out of bounds.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "zeus/dbc/codec.hpp"
#include "zeus/dbc/parser.hpp"
#include "zeus/dbc/writer.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace zeus::dbc;
  // Large inputs only slow the search down (each run parses three times under ASan).
  if (size > 32 * 1024) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  for (bool strict : {true, false}) {
    ParseOptions options;
    options.strict = strict;
    const ParseResult r = parse_string(text, options);
    if (!r.ok()) continue;
    ParseOptions lenient;
    lenient.strict = false;
    const ParseResult again = parse_string(write_string(r.value()), lenient);
    if (!again.ok() || !(again.value() == r.value())) std::abort();  // writer lost something
    std::array<DecodedSignal, 512> out{};
    for (const Message& m : r.value().messages) {
      if (m.signals.size() > out.size()) continue;
      const std::size_t n = size < 64 ? size : 64;
      decode(m, std::span<const std::uint8_t>(data, n), out);
    }
  }
  return 0;
}
