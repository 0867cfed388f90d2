// zeus-bench's flags: each one parsed, the environment under them, every bad one named.
#include "zeus/bench/options.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace zeus::bench {
namespace {

BenchOptions parse(std::vector<std::string> args, std::map<std::string, std::string> env = {}) {
  return parse_options(args, env);
}

std::string error_of(std::vector<std::string> args, std::map<std::string, std::string> env = {}) {
  try {
    parse_options(args, env);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(BenchOptions, DefaultsAreARouteDriveOnFreeResources) {
  const auto o = parse({});
  EXPECT_FALSE(o.headless);
  EXPECT_EQ(o.duration_s, 0);
  EXPECT_TRUE(o.can.empty());
  EXPECT_FALSE(o.domain.has_value());
  EXPECT_FALSE(o.port_base.has_value());
  EXPECT_EQ(o.client, ClientKind::kRoute);
  EXPECT_EQ(o.profile, "zeus_dbw");
}

TEST(BenchOptions, ReadsEveryFlagBothWays) {
  const auto file = std::filesystem::temp_directory_path() / "zeus_bench_options_route.yaml";
  std::ofstream(file) << "route: []\n";
  const auto o = parse({"--headless", "--duration", "60", "--can=vcan0", "--domain", "7",
                        "--port-base", "41000", "--client", "sine", "--scenario", file.string(),
                        "--bus", "b1", "--profile", "gm_global_a", "--record", "bus.log"});
  EXPECT_TRUE(o.headless);
  EXPECT_EQ(o.duration_s, 60);
  EXPECT_EQ(o.can, "vcan0");
  EXPECT_EQ(o.domain, 7u);
  EXPECT_EQ(o.port_base, 41000);
  EXPECT_EQ(o.client, ClientKind::kSine);
  EXPECT_EQ(o.scenario, file);
  EXPECT_EQ(o.bus, "b1");
  EXPECT_EQ(o.profile, "gm_global_a");
  EXPECT_EQ(o.record.filename(), "bus.log");
}

TEST(BenchOptions, FlagsOverrideTheEnvironment) {
  const std::map<std::string, std::string> env{{"ZEUS_BENCH_SECONDS", "30"},
                                               {"ZEUS_DDS_DOMAIN", "3"},
                                               {"ZEUS_BENCH_CLIENT", "none"},
                                               {"ZEUS_BENCH_PORT_BASE", "42000"}};
  const auto from_env = parse({}, env);
  EXPECT_EQ(from_env.duration_s, 30);
  EXPECT_EQ(from_env.domain, 3u);
  EXPECT_EQ(from_env.client, ClientKind::kNone);
  EXPECT_EQ(from_env.port_base, 42000);
  const auto flags = parse({"--duration", "5", "--domain", "4"}, env);
  EXPECT_EQ(flags.duration_s, 5);
  EXPECT_EQ(flags.domain, 4u);
}

TEST(BenchOptions, RefusesWhatItDoesNotTakeNamingIt) {
  EXPECT_EQ(error_of({"--bogus"}),
            "unknown argument '--bogus' (zeus-bench --help lists the flags)");
  EXPECT_EQ(error_of({"build"}), "unknown argument 'build' (zeus-bench --help lists the flags)");
  EXPECT_EQ(error_of({"--duration"}), "--duration needs a value");
  EXPECT_EQ(error_of({"--duration", "soon"}),
            "--duration: 'soon' is not a number of seconds (0..1000000)");
  EXPECT_EQ(error_of({"--duration", "-1"}),
            "--duration: '-1' is not a number of seconds (0..1000000)");
  EXPECT_EQ(error_of({"--headless=yes"}), "--headless takes no value");
  EXPECT_EQ(error_of({"--domain", "233"}), "--domain: '233' is not a whole number in 0..232");
  EXPECT_EQ(error_of({"--port-base", "80"}),
            "--port-base: '80' is not a whole number in 1024..65532");
  EXPECT_EQ(error_of({"--client", "sin"}),
            "--client: 'sin' is not known (route, sine, reference or none)");
  EXPECT_EQ(error_of({"--scenario", "/nowhere/route.yaml"}),
            "--scenario: '/nowhere/route.yaml' is not a file");
  EXPECT_EQ(error_of({"--can", "vcan 0"}),
            "--can: 'vcan 0' is not a network interface name (e.g. vcan0)");
  EXPECT_EQ(error_of({}, {{"ZEUS_BENCH_CLIENT", "sin"}}),
            "ZEUS_BENCH_CLIENT: 'sin' is not known (route, sine, reference or none)");
  EXPECT_EQ(error_of({}, {{"ZEUS_BENCH_SECONDS", "x"}}),
            "ZEUS_BENCH_SECONDS: 'x' is not a number of seconds (0..1000000)");
}

TEST(BenchOptions, TheFlagTableListsEveryFlagOnce) {
  std::set<std::string> names;
  for (const auto& f : flag_table()) EXPECT_TRUE(names.insert(f.name).second) << f.name;
  for (const char* name : {"--scenario", "--headless", "--duration", "--can", "--check-args"})
    EXPECT_TRUE(names.count(name)) << name;
  EXPECT_NE(usage_text().find("--duration VALUE"), std::string::npos);
}

}  // namespace
}  // namespace zeus::bench
