// Field access for one NMEA sentence: every parse names the sentence type, field index and
// field meaning when it fails, so a bad byte on the wire is easy to trace.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "zeus/gnss/nmea.hpp"

namespace zeus::gnss::nmea::detail {

class FieldError : public std::exception {
 public:
  explicit FieldError(std::string message) : message_(std::move(message)) {}
  const char* what() const noexcept override { return message_.c_str(); }

 private:
  std::string message_;
};

class Fields {
 public:
  Fields(std::string_view type, std::vector<std::string_view> fields)
      : type_(type), fields_(std::move(fields)) {}

  std::size_t size() const { return fields_.size(); }
  std::string_view raw(std::size_t i) const { return i < fields_.size() ? fields_[i] : ""; }
  bool empty(std::size_t i) const { return raw(i).empty(); }

  double number(std::size_t i, const char* what) const;  // NaN when empty
  int integer(std::size_t i, const char* what, int fallback) const;
  int signed_integer(std::size_t i, const char* what, int fallback) const;       // "-05", "+03"
  char letter(std::size_t i, const char* what, std::string_view allowed) const;  // 0 if empty
  // ddmm.mmmm + N/S (or dddmm.mmmm + E/W); NaN when empty.
  double angle(std::size_t value, std::size_t hemisphere, bool latitude) const;
  Utc utc(std::size_t i) const;
  Date date_ddmmyy(std::size_t i) const;
  std::string text(std::size_t i) const { return std::string(raw(i)); }
  [[noreturn]] void fail(std::size_t i, const char* what, const char* expected) const;

 private:
  std::string_view type_;
  std::vector<std::string_view> fields_;
};

}  // namespace zeus::gnss::nmea::detail
