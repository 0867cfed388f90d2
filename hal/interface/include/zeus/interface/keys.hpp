// The keys of a secured zeus link (DDS Security, PKI-DH): an identity CA that signs every
// participant's certificate, a permissions CA that signs the governance and each participant's
// permissions, and per participant an identity directory holding what Cyclone loads
// (zeus/interface/security.hpp names the files).
//
// A keys directory (`zeusctl keys init DIR`):
//   identity_ca.pem, identity_ca_key.pem       the identity CA
//   permissions_ca.pem, permissions_ca_key.pem the permissions CA
//   governance-<none|sign|encrypt>.xml/.p7s     the domain's rules, one per sensor protection
//   crl.pem                                     identities no longer trusted (signed, maybe empty)
//   identities/<name>/                          what `issue` wrote for one participant
// Everything is made and signed with libcrypto (EC P-256 keys, SHA-256 signatures, S/MIME
// detached text signatures as `openssl smime -sign -text` makes them); nothing is hand-made.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace zeus::interface::keys {

class KeyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// zeusd publishes state, status, replies and sensors and reads commands, requests and
// heartbeats; a commander writes commands, requests and heartbeats and reads everything; an
// observer only reads.
enum class Role : std::uint8_t { kZeusd, kCommander, kObserver };
const char* to_string(Role role);
std::optional<Role> parse_role(std::string_view text);

// How sensor topics are protected; commands, requests, replies, state and status are always
// encrypted and access-controlled.
enum class Protection : std::uint8_t { kNone, kSign, kEncrypt };
const char* to_string(Protection protection);
std::optional<Protection> parse_protection(std::string_view text);

// Unix seconds.
struct Validity {
  std::int64_t not_before_s = 0;
  std::int64_t not_after_s = 0;
};
// From one minute ago (clock differences between hosts) to `days` from now.
Validity validity_for_days(int days);

// The partition a participant's inbound writers (command, request, heartbeat) use: its
// permissions allow only this one, so zeusd reads the authenticated name from it.
std::string partition_of(std::string_view name);
inline constexpr const char* kPartitionPrefix = "zeus.id.";
// The subject every certificate and grant carries.
std::string subject_of(std::string_view name);

// The documents themselves (unsigned XML), for reading and for tests that sign their own.
std::string governance_xml(Protection sensors);
std::string permissions_xml(std::string_view name, Role role, const Validity& validity);

// Creates the keys directory (refuses one that already holds a CA). CAs valid `ca_days`.
void init(const std::filesystem::path& dir, int ca_days = 3650);

struct IssueOptions {
  Role role = Role::kObserver;
  Validity validity = validity_for_days(365);
  Protection sensors = Protection::kSign;  // which governance the identity gets
};
// Issues `name` (ROS name rules: [a-z][a-z0-9_]*) from the keys directory: a key, a certificate
// signed by the identity CA, the role's permissions signed by the permissions CA, the chosen
// governance, both CA certificates and the CRL, in `dir`/identities/<name>/ (replaced if it was
// there). Returns that directory.
std::filesystem::path issue(const std::filesystem::path& dir, std::string_view name,
                            const IssueOptions& options);

// Stops trusting `name`: its certificate's serial joins the CRL, which is re-signed and copied
// into every identity directory under `dir`/identities (each participant loads the CRL from
// its own identity directory, so a participant started with the new one refuses `name`).
void revoke(const std::filesystem::path& dir, std::string_view name);

// Signs `document` with a certificate and its key as an S/MIME detached text signature.
std::string sign_smime(std::string_view document, const std::filesystem::path& cert_pem,
                       const std::filesystem::path& key_pem);

}  // namespace zeus::interface::keys
