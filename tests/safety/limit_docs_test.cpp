// The docs' limits tables are the limit table: docs/vehicle.md (for profile writers) and
// docs/safety.md (for readers of the core) each list every limit with its key, unit and range,
// in the table's order, and nothing else. Changing a range in limit_table.hpp fails this test
// until both docs say the same.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "zeus/safety/limit_table.hpp"

namespace zeus::safety::test {
namespace {

struct Row {
  std::string key, unit, range;
  bool operator==(const Row&) const = default;
};

std::string trim(std::string cell) {
  const auto not_space = [](unsigned char c) { return !std::isspace(c); };
  cell.erase(cell.begin(), std::find_if(cell.begin(), cell.end(), not_space));
  cell.erase(std::find_if(cell.rbegin(), cell.rend(), not_space).base(), cell.end());
  if (cell.size() >= 2 && cell.front() == '`' && cell.back() == '`') {
    cell = cell.substr(1, cell.size() - 2);
  }
  return cell;
}

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line.substr(1));  // after the leading '|'
  std::string cell;
  while (std::getline(in, cell, '|')) out.push_back(trim(cell));
  if (!out.empty() && out.back().empty()) out.pop_back();
  return out;
}

// The rows of the one table whose header starts "| key | unit | range |"; a second such table
// or none is a failure.
std::vector<Row> doc_rows(const std::filesystem::path& doc) {
  std::ifstream in(doc);
  EXPECT_TRUE(in.good()) << doc;
  std::vector<Row> rows;
  int tables = 0;
  bool inside = false;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] != '|') {
      inside = false;
      continue;
    }
    const auto c = cells(line);
    if (!inside) {
      inside = c.size() >= 3 && c[0] == "key" && c[1] == "unit" && c[2] == "range";
      tables += inside ? 1 : 0;
      if (inside) std::getline(in, line);  // the |---| line
      continue;
    }
    EXPECT_GE(c.size(), 3U) << doc << ": " << line;
    if (c.size() >= 3) rows.push_back({c[0], c[1] == "-" ? "" : c[1], c[2]});
  }
  EXPECT_EQ(tables, 1) << doc << ": expected one table headed | key | unit | range |";
  return rows;
}

std::vector<Row> table_rows() {
  std::vector<Row> rows;
  for (const LimitSpec& spec : kLimitTable) {
    rows.push_back({std::string(spec.section) + "." + std::string(spec.key), std::string(spec.unit),
                    range_text(spec)});
  }
  return rows;
}

void expect_doc_lists_the_table(const char* doc) {
  const auto rows = doc_rows(std::filesystem::path(ZEUS_SOURCE_DIR) / doc);
  const auto expected = table_rows();
  for (std::size_t i = 0; i < std::max(rows.size(), expected.size()); ++i) {
    const auto line = [](const std::vector<Row>& r, std::size_t k) {
      if (k >= r.size()) return std::string("(none)");
      return "| `" + r[k].key + "` | " + (r[k].unit.empty() ? "-" : "`" + r[k].unit + "`") +
             " | `" + r[k].range + "` |";
    };
    EXPECT_EQ(line(rows, i), line(expected, i)) << doc << ", row " << i + 1;
  }
}

TEST(LimitDocs, VehicleMdListsTheLimitTable) {
  expect_doc_lists_the_table("docs/vehicle.md");
}

TEST(LimitDocs, SafetyMdListsTheLimitTable) {
  expect_doc_lists_the_table("docs/safety.md");
}

}  // namespace
}  // namespace zeus::safety::test
