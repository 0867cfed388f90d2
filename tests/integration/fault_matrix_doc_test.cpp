// docs/safety.md's fault matrix is the table in fault_matrix.cpp, and every cell it says is
// covered names a test that exists. ZEUS_UPDATE_DOCS=1 rewrites the doc's table instead of
// failing (then review the diff).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "fault_matrix.hpp"

namespace zeus::itest {
namespace {

const std::filesystem::path kRoot = ZEUS_SOURCE_DIR;

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(FaultMatrixDoc, SafetyMdHoldsTheTable) {
  const auto doc_path = kRoot / "docs/safety.md";
  std::string doc = slurp(doc_path);
  const auto begin = doc.find(kFaultMatrixBegin);
  const auto end = doc.find(kFaultMatrixEnd);
  ASSERT_NE(begin, std::string::npos) << doc_path << ": no line " << kFaultMatrixBegin;
  ASSERT_NE(end, std::string::npos) << doc_path << ": no line " << kFaultMatrixEnd;
  ASSERT_LT(begin, end);
  const auto body = begin + kFaultMatrixBegin.size() + 1;
  const std::string expected = fault_matrix_markdown();
  const std::string actual = doc.substr(body, end - body);
  if (actual == expected) return;
  if (const char* update = std::getenv("ZEUS_UPDATE_DOCS"); update && std::string(update) == "1") {
    doc.replace(body, end - body, expected);
    std::ofstream(doc_path) << doc;
    std::printf("rewrote the fault matrix in %s\n", doc_path.c_str());
    return;
  }
  ADD_FAILURE() << doc_path.string()
                << ": the fault matrix differs from tests/integration/fault_matrix.cpp (run "
                   "ZEUS_UPDATE_DOCS=1 zeus_fault_matrix_doc_tests to regenerate it); expected:\n"
                << expected;
}

// Every TEST/TEST_F name under tests/, as "Suite.Name".
std::set<std::string> defined_tests() {
  const std::regex test(R"(\bTEST(?:_F)?\(\s*(\w+)\s*,\s*(\w+)\s*\))");
  std::set<std::string> names;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(kRoot / "tests")) {
    if (entry.path().extension() != ".cpp") continue;
    const std::string text = slurp(entry.path());
    for (std::sregex_iterator it(text.begin(), text.end(), test), stop; it != stop; ++it) {
      names.insert((*it)[1].str() + "." + (*it)[2].str());
    }
  }
  return names;
}

TEST(FaultMatrixDoc, EveryCoveredCellNamesATestThatExists) {
  const auto tests = defined_tests();
  ASSERT_FALSE(tests.empty());
  std::set<std::string_view> ids;
  for (const FaultCell& c : fault_matrix()) {
    switch (c.coverage) {
      case Coverage::kElsewhere:
        EXPECT_TRUE(tests.contains(std::string(c.test)))
            << c.fault << " in " << to_string(c.mode) << ": no test " << c.test;
        break;
      case Coverage::kMatrix:
        EXPECT_FALSE(c.id.empty()) << c.fault;
        EXPECT_TRUE(ids.insert(c.id).second) << "two cells named " << c.id;
        break;
      case Coverage::kNotYet:
        EXPECT_FALSE(c.test.empty()) << c.fault << ": say what is missing";
        break;
      case Coverage::kUntestable:
        EXPECT_FALSE(c.test.empty()) << c.fault << ": say why it cannot be a test";
        break;
    }
    // A cell said to run on the kernel vcan is a test that vm.fault_matrix can run.
    if (c.buses == Buses::kVbusAndVcan) {
      EXPECT_TRUE(c.coverage == Coverage::kMatrix || c.coverage == Coverage::kElsewhere)
          << c.fault << " in " << to_string(c.mode) << ": on the kernel vcan, but no test";
    }
    EXPECT_FALSE(c.end.empty()) << c.fault;
    EXPECT_FALSE(c.bus.empty()) << c.fault;
  }
}

}  // namespace
}  // namespace zeus::itest
