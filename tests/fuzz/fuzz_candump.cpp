// libFuzzer: the candump reader must never crash; an accepted line written back in -L format
// must read back as the same frame.
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include "zeus/dbc/candump.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace zeus::dbc;
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  CandumpReader reader(in, "fuzz");
  while (auto next = reader.next()) {
    if (!next->ok()) continue;
    const CandumpRecord& record = next->value();
    if (record.interface.find_first_of(" \t") != std::string::npos) continue;
    const std::string line = format_candump(record, CandumpFormat::kLog);
    auto back = parse_candump_line(line);
    if (!back.ok() || !(back.value().frame == record.frame)) std::abort();
  }
  return 0;
}
