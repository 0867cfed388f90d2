#include "keys_command.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "zeus/interface/keys.hpp"
#include "zeus/interface/security.hpp"

namespace zeus::zeusctl {

namespace keys = zeus::interface::keys;

int run_keys(int argc, char** argv) {
  CLI::App app{"zeusctl keys: identities and permissions for a secured zeus link (DDS Security)",
               "zeusctl keys"};
  app.require_subcommand(1);
  std::string dir, name, role_text, sensors_text = "sign";
  int days = 365;
  int ca_days = 3650;

  auto* init = app.add_subcommand("init",
                                  "create the identity CA, the permissions CA and the "
                                  "signed governance (one per sensor protection)");
  init->add_option("DIR", dir, "keys directory (created; must hold no CA yet)")->required();
  init->add_option("--days", ca_days, "validity of the two CAs")->check(CLI::Range(1, 36500));

  auto* issue = app.add_subcommand(
      "issue", "issue an identity: key, certificate, the role's signed permissions, governance");
  issue->add_option("NAME", name, "identity name, [a-z][a-z0-9_]*")->required();
  issue->add_option("--ca", dir, "keys directory made by `zeusctl keys init`")->required();
  issue->add_option("--role", role_text, "zeusd | commander | observer")
      ->required()
      ->check(CLI::IsMember({"zeusd", "commander", "observer"}));
  issue->add_option("--days", days, "validity of the certificate and permissions")
      ->check(CLI::Range(1, 36500));
  issue
      ->add_option("--sensors", sensors_text,
                   "sensor topic protection in the governance: none | sign | encrypt (every "
                   "participant of a car must get the same)")
      ->check(CLI::IsMember({"none", "sign", "encrypt"}));

  auto* revoke = app.add_subcommand(
      "revoke",
      "stop trusting an identity: its certificate joins the CRL (copy crl.pem to "
      "every participant, zeusd first, and restart them)");
  revoke->add_option("NAME", name, "identity name")->required();
  revoke->add_option("--ca", dir, "keys directory")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 3;
  }
  try {
    if (*init) {
      keys::init(dir, ca_days);
      std::cout << fmt::format(
          "keys directory {}: identity CA, permissions CA, governance "
          "(none, sign, encrypt) and an empty CRL\n",
          dir);
    } else if (*issue) {
      keys::IssueOptions options;
      options.role = *keys::parse_role(role_text);
      options.validity = keys::validity_for_days(days);
      options.sensors = *keys::parse_protection(sensors_text);
      const auto out = keys::issue(dir, name, options);
      const auto info = interface::check_identity(out);
      std::cout << fmt::format("identity {} ({}, role {}, sensors {}, {} days): {}\n", info.name,
                               info.subject, role_text, sensors_text, days, out.string());
    } else {
      keys::revoke(dir, name);
      std::cout << fmt::format(
          "revoked {}: {}/crl.pem re-signed and copied into every identity under {}/identities; "
          "give it to every participant that is elsewhere, and restart them\n",
          name, dir, dir);
    }
  } catch (const std::exception& e) {
    std::cerr << "zeusctl keys: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace zeus::zeusctl
