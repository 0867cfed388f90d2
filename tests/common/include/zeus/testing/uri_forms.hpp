// The documented URI forms of a device kind, each with what its parser must make of it: one
// table per kind (its own grammar), one check for all of them.
#pragma once

#include <gtest/gtest.h>

#include <cstddef>
#include <initializer_list>

namespace zeus::testing {

struct UriForm {
  const char* text;
  const char* scheme;
  const char* rest;
  std::size_t options;  // how many query options the parser kept
};

// `parse(text)` returns a hal::Uri (or anything with scheme, rest and query).
template <class Parse>
void expect_uri_forms(std::initializer_list<UriForm> forms, Parse parse) {
  for (const UriForm& f : forms) {
    const auto u = parse(f.text);
    EXPECT_EQ(u.scheme, f.scheme) << f.text;
    EXPECT_EQ(u.rest, f.rest) << f.text;
    EXPECT_EQ(u.query.size(), f.options) << f.text;
  }
}

}  // namespace zeus::testing
