// Run against an installed zeus: its shipped profile and DBC load from the installation's data
// directory (argv[1], <prefix>/share/zeus) and name their command messages, and the client
// library refuses what a car without a gear command cannot do. Prints one line per check.
#include <cstdio>
#include <filesystem>
#include <zeus/can/can_bus.hpp>
#include <zeus/client/client.hpp>
#include <zeus/dbc/codec.hpp>
#include <zeus/vehicle/profile.hpp>

int main(int argc, char** argv) {
  if (argc != 2) return std::fputs("usage: zeus-consumer-check SHARE_DIR\n", stderr), 2;
  const std::filesystem::path share = argv[1];
  auto profile = zeus::vehicle::load_profile(share / "daemon/profiles/zeus_dbw.yaml");
  if (!profile) return std::fprintf(stderr, "profile: %s\n", profile.error_message().c_str()), 1;
  const zeus::dbc::Database& db = *profile.value().dbc;
  std::printf("profile %s: %zu commands, DBC %s with %zu messages\n", profile.value().name.c_str(),
              profile.value().commands.size(), profile.value().dbc_path.c_str(),
              db.messages.size());
  const zeus::dbc::Message* steering = db.find_message(profile.value().commands.front().name);
  if (!steering) return std::fputs("first command message not in the DBC\n", stderr), 1;
  std::printf("command %s: id 0x%X, %zu signals\n", steering->name.c_str(), steering->id,
              steering->signals.size());

  zeus::client::Capabilities car;
  car.vehicle_profile = "gm_global_a";
  zeus::client::Command shift;
  shift.gear = zeus::client::Gear::kDrive;
  const auto why = zeus::client::unsupported(shift, car);
  if (!why)
    return std::fputs("a gear on a car without a gear command was not refused\n", stderr), 1;
  std::printf("client: %s\n", why->c_str());
  std::puts("zeus consumer: ok");
  return 0;
}
