// A key directory made for one test: its identity and permissions CAs and zeusd's identity
// "car", with more identities issued on demand; removed when the test ends.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

#include "zeus/interface/keys.hpp"

namespace zeus::itest {

class TestKeys {
 public:
  explicit TestKeys(const std::string& tag)
      : dir_(std::filesystem::temp_directory_path() /
             ("zeus-" + tag + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(dir_);
    interface::keys::init(dir_);
    zeusd_ = issue("car", interface::keys::Role::kZeusd);
  }
  ~TestKeys() { std::filesystem::remove_all(dir_); }
  TestKeys(const TestKeys&) = delete;
  TestKeys& operator=(const TestKeys&) = delete;

  const std::filesystem::path& dir() const { return dir_; }
  const std::filesystem::path& zeusd() const { return zeusd_; }
  std::filesystem::path issue(const std::string& name, interface::keys::Role role) const {
    interface::keys::IssueOptions options;
    options.role = role;
    return interface::keys::issue(dir_, name, options);
  }

 private:
  std::filesystem::path dir_;
  std::filesystem::path zeusd_;
};

}  // namespace zeus::itest
