// The strict YAML reader: every read, every error's place, key, problem and value.
#include "zeus/hal/yaml_reader.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "zeus/testing/error_of.hpp"

namespace zeus::hal {
namespace {

const std::string kFile = "/etc/zeus/x.yaml";

YamlMap root_of(const std::string& yaml) {
  return YamlMap(kFile, parse_yaml(yaml, kFile), "");
}

std::string error_of(const std::function<void()>& f) {
  return testing::error_of<ConfigError>(f);
}

TEST(ConfigError, FormatsThePartsThatAreKnown) {
  EXPECT_STREQ(
      ConfigError({"a.yaml", 3, 12}, "control.rate_hz", "expected a number", "fast").what(),
      "a.yaml:3:12: control.rate_hz: expected a number (fast)");
  EXPECT_STREQ(ConfigError({"a.yaml"}, "vehicle.profile", "missing").what(),
               "a.yaml: vehicle.profile: missing");
  EXPECT_STREQ(ConfigError({"a.yaml"}, "", "cannot open file").what(), "a.yaml: cannot open file");
  EXPECT_STREQ(ConfigError({}, "", "no calibration for this model").what(),
               "no calibration for this model");
  EXPECT_STREQ(ConfigError({"", 2, 1}, "k", "given twice").what(), "<config>:2:1: k: given twice");
  const ConfigError e({"a.yaml", 1, 2}, "k", "bad", "");
  EXPECT_STREQ(e.what(), "a.yaml:1:2: k: bad ()");
  EXPECT_EQ(e.place().line, 1);
  EXPECT_EQ(e.place().column, 2);
  EXPECT_EQ(e.key(), "k");
  EXPECT_EQ(e.problem(), "bad");
  EXPECT_EQ(e.value(), "");
}

TEST(YamlReader, ReadsEveryTypeAndLeavesAbsentOnesAlone) {
  YamlMap m = root_of(
      "n: 2.5\ni: -3\nu: 7\nf: true\ns: text\np: sub/file.yaml\nabs: /x/y\nnull_one:\n"
      "m: {a: 1}\nl: [1, 2]\n");
  double n = 0;
  int i = 0;
  std::uint32_t u = 0;
  bool f = false;
  std::string s;
  std::filesystem::path p, a;
  EXPECT_TRUE(m.number("n", n));
  EXPECT_TRUE(m.integer("i", i));
  EXPECT_TRUE(m.integer("u", u));
  EXPECT_TRUE(m.flag("f", f));
  EXPECT_TRUE(m.text("s", s, {"text", "other"}));
  EXPECT_TRUE(m.path("p", p));
  EXPECT_TRUE(m.path("abs", a));
  EXPECT_EQ(n, 2.5);
  EXPECT_EQ(i, -3);
  EXPECT_EQ(u, 7u);
  EXPECT_TRUE(f);
  EXPECT_EQ(s, "text");
  EXPECT_EQ(p, "/etc/zeus/sub/file.yaml");  // relative to the file
  EXPECT_EQ(a, "/x/y");
  double untouched = 9;
  EXPECT_EQ(error_of([&] { m.number("null_one", untouched); }),
            "/etc/zeus/x.yaml:8:1: null_one: no value given (write one or remove the key)");
  EXPECT_FALSE(m.number("absent", untouched));
  EXPECT_EQ(untouched, 9);
  auto sub = m.map("m");
  ASSERT_TRUE(sub.has_value());
  EXPECT_EQ(sub->key_path("a"), "m.a");
  int sub_a = 0;
  EXPECT_TRUE(sub->integer("a", sub_a));
  sub->finish();
  auto list = m.list("l");
  ASSERT_TRUE(list.has_value());
  EXPECT_EQ(list->size(), 2u);
  EXPECT_EQ(list->number(1), 2.0);
  EXPECT_FALSE(m.map("absent").has_value());
  EXPECT_FALSE(m.list("absent").has_value());
  m.finish();
}

// `key:` with nothing after it is never the default: whichever type is read, it is an error at
// the key's own line.
TEST(YamlReader, AKeyWithNoValueIsAnErrorNotTheDefault) {
  YamlMap m = root_of("a: 1\nempty:\n");
  double d = 0;
  int i = 0;
  bool b = false;
  std::string s;
  const std::string expected =
      "/etc/zeus/x.yaml:2:1: empty: no value given (write one or remove the key)";
  EXPECT_EQ(error_of([&] { m.number("empty", d); }), expected);
  EXPECT_EQ(error_of([&] { m.integer("empty", i); }), expected);
  EXPECT_EQ(error_of([&] { m.flag("empty", b); }), expected);
  EXPECT_EQ(error_of([&] { m.text("empty", s); }), expected);
  EXPECT_EQ(error_of([&] { m.list("empty"); }), expected);
  EXPECT_TRUE(m.has("empty"));
}

TEST(YamlReader, TypeErrorsNameThePlaceTheKeyTheExpectedTypeAndTheValue) {
  const std::string yaml = "control:\n  rate_hz: fast\n  n: 5\n  b: maybe\n  s: [a]\n  i: 1.5\n";
  auto control = [&] { return *root_of(yaml).map("control"); };
  double d = 0;
  int i = 0;
  bool b = false;
  std::string s;
  EXPECT_EQ(error_of([&] { control().number("rate_hz", d); }),
            "/etc/zeus/x.yaml:2:12: control.rate_hz: expected a number (fast)");
  EXPECT_EQ(error_of([&] { control().number("n", d, 10, 1000); }),
            "/etc/zeus/x.yaml:3:6: control.n: outside [10, 1000] (5)");
  EXPECT_EQ(error_of([&] { control().number("n", d, 10); }),
            "/etc/zeus/x.yaml:3:6: control.n: below the minimum 10 (5)");
  EXPECT_EQ(error_of([&] { control().integer("n", i, 0, 4); }),
            "/etc/zeus/x.yaml:3:6: control.n: outside [0, 4] (5)");
  EXPECT_EQ(error_of([&] { control().integer("i", i); }),
            "/etc/zeus/x.yaml:6:6: control.i: expected an integer (1.5)");
  EXPECT_EQ(error_of([&] { control().flag("b", b); }),
            "/etc/zeus/x.yaml:4:6: control.b: expected true or false (maybe)");
  EXPECT_EQ(error_of([&] { control().text("s", s); }),
            "/etc/zeus/x.yaml:5:6: control.s: expected a string ([a])");
  EXPECT_EQ(error_of([&] {
              control().text("rate_hz", s, {"slow", "medium"});
            }),
            "/etc/zeus/x.yaml:2:12: control.rate_hz: not one of slow|medium (fast)");
  EXPECT_EQ(error_of([&] { control().integer("s", i); }),
            "/etc/zeus/x.yaml:5:6: control.s: expected an integer ([a])");
  EXPECT_EQ(error_of([&] { root_of("control: 3").map("control"); }),
            "/etc/zeus/x.yaml:1:10: control: expected a mapping (3)");
  EXPECT_NE(error_of([&] {
              root_of("control:\nx: 1").map("control");
            }).find("control: expected a mapping"),
            std::string::npos);
  EXPECT_EQ(error_of([&] { root_of("l: {a: 1}").list("l"); }),
            "/etc/zeus/x.yaml:1:4: l: expected a list ({a: 1})");
  EXPECT_EQ(error_of([&] { root_of("- 1"); }), "/etc/zeus/x.yaml:1:1: expected a mapping ([1])");
  const std::string long_list = "k: [" + std::string(100, 'x') + "]";
  const std::string e = error_of([&] { root_of(long_list).map("k"); });
  EXPECT_EQ(e, "/etc/zeus/x.yaml:1:4: k: expected a mapping ([" + std::string(56, 'x') + "...)");
}

TEST(YamlReader, NonFiniteNumbersAreRejected) {
  double d = 0;
  EXPECT_EQ(error_of([&] { root_of("x: .nan").number("x", d); }),
            "/etc/zeus/x.yaml:1:4: x: not a finite number (.nan)");
  EXPECT_EQ(error_of([&] { root_of("x: -.inf").number("x", d); }),
            "/etc/zeus/x.yaml:1:4: x: not a finite number (-.inf)");
}

TEST(YamlReader, UnknownKeysAreErrorsListingTheAllowedOnes) {
  const std::string yaml = "control:\n  rate_hz: 100\n  ratehz: 10\n";
  auto control = *root_of(yaml).map("control");
  double d = 0;
  control.number("rate_hz", d);
  control.has("status_period_s");  // asked about, so allowed, though absent
  EXPECT_EQ(error_of([&] { control.finish(); }),
            "/etc/zeus/x.yaml:3:3: control.ratehz: unknown key; allowed: rate_hz, status_period_s");
  EXPECT_EQ(error_of([&] { root_of("a: 1").finish(); }),
            "/etc/zeus/x.yaml:1:1: a: unknown key; none are allowed here");
}

TEST(YamlReader, KeysGivenTwiceOrNotStringsAreErrors) {
  auto twice = root_of("a: 1\nb: 2\na: 3\n");
  twice.has("a");
  twice.has("b");
  EXPECT_EQ(error_of([&] { twice.finish(); }), "/etc/zeus/x.yaml:3:1: a: given twice");
  auto odd = root_of("? [a, b]\n: 1\n");
  EXPECT_NE(error_of([&] { odd.finish(); }).find("a key is not a string"), std::string::npos);
}

TEST(YamlReader, FailAndRequireNameTheKeyWhereverItIs) {
  auto m = root_of("name: g\nitems:\n  - {x: 1}\n  - 2\n");
  EXPECT_EQ(error_of([&] { m.fail("name", "used twice"); }),
            "/etc/zeus/x.yaml:1:7: name: used twice (g)");
  EXPECT_EQ(error_of([&] { m.require("profile", "path to the profile"); }),
            "/etc/zeus/x.yaml:1:1: profile: missing (path to the profile)");
  EXPECT_EQ(error_of([&] { m.require("other"); }), "/etc/zeus/x.yaml:1:1: other: missing");
  auto items = *m.list("items");
  EXPECT_EQ(items.key_path(1), "items[1]");
  auto first = items.map(0);
  EXPECT_EQ(first.key_path("x"), "items[0].x");
  EXPECT_EQ(error_of([&] { first.require("y"); }), "/etc/zeus/x.yaml:3:5: items[0].y: missing");
  EXPECT_EQ(error_of([&] { items.map(1); }),
            "/etc/zeus/x.yaml:4:5: items[1]: expected a mapping (2)");
  EXPECT_EQ(error_of([&] { items.fail(1, "not a laser"); }),
            "/etc/zeus/x.yaml:4:5: items[1]: not a laser (2)");
  EXPECT_EQ(error_of([&] { items.fail("empty"); }), "/etc/zeus/x.yaml:3:3: items: empty");
}

TEST(YamlReader, SyntaxErrorsAndMissingFilesHaveTheirPlace) {
  const std::string e = error_of([] { parse_yaml("vehicle: {profile: a\n", "z.yaml"); });
  EXPECT_EQ(e.substr(0, 7), "z.yaml:") << e;
  EXPECT_NE(e.find("YAML syntax error"), std::string::npos) << e;
  EXPECT_EQ(error_of([] { read_config_file("/nonexistent/z.yaml"); }),
            "/nonexistent/z.yaml: cannot open file");
}

}  // namespace
}  // namespace zeus::hal
