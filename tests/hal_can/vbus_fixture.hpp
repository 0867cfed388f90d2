// Each vbus test gets its own ZEUS_VBUS_DIR, so runs in parallel never share a bus.
#pragma once

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <string>

namespace zeus::can::test {

class VbusTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "zeus-vbus-test.XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    root_ = pattern;
    ::setenv("ZEUS_VBUS_DIR", root_.c_str(), 1);
  }
  void TearDown() override {
    ::unsetenv("ZEUS_VBUS_DIR");
    std::error_code ec;
    std::filesystem::remove_all(root_, ec);
  }
  std::size_t socket_files(const std::string& bus) const {
    std::size_t n = 0;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(root_ / bus, ec)) {
      if (e.path().extension() == ".sock") ++n;
    }
    return n;
  }
  std::filesystem::path root_;
};

}  // namespace zeus::can::test
