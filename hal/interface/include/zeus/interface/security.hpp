// A secured zeus participant: which files an identity directory holds, the Cyclone DDS
// Security properties made from them, the checks run before Cyclone sees them, and the
// translation of what Cyclone logs when it refuses a peer into one sentence naming the cause.
//
// Cyclone's own reasons are terse and go to its log ("validate_remote_identity: Certificate
// verify failed", "Remote participant ... governance ... mismatch"); a participant created
// through create_participant() with an identity keeps every security refusal Cyclone logs in
// this process, translated, for security_refusals(). Clients report them when discovery or a
// writer fails.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace zeus::interface {

namespace identity_files {
inline constexpr const char* kIdentityCa = "identity_ca.pem";
inline constexpr const char* kCertificate = "identity.pem";
inline constexpr const char* kPrivateKey = "identity_key.pem";
inline constexpr const char* kPermissionsCa = "permissions_ca.pem";
inline constexpr const char* kGovernance = "governance.p7s";
inline constexpr const char* kPermissions = "permissions.p7s";
inline constexpr const char* kCrl = "crl.pem";  // optional: identities no longer trusted
}  // namespace identity_files

class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct IdentityInfo {
  std::string name;     // the certificate's common name (the identity's name)
  std::string subject;  // e.g. CN=alice,O=zeus
  std::int64_t not_after_s = 0;
};

// Checks an identity directory the way Cyclone will (files present and readable, the
// certificate signed by the identity CA, valid now and not revoked, the key matching it, the
// governance and permissions signed by the permissions CA, the certificate's subject granted in
// the permissions). Throws SecurityError with one sentence naming the cause and the file.
IdentityInfo check_identity(const std::filesystem::path& dir);

// Adds the dds.sec.* properties for `dir` (plugins, CAs, certificate, key, documents, CRL).
void add_security_properties(dds_qos_t* qos, const std::filesystem::path& dir);

// One sentence for a Cyclone log line about a security refusal; "" when the line is not one.
std::string translate_security_log(std::string_view line);

// Every security refusal Cyclone logged in this process so far (translated, de-duplicated,
// oldest first, at most 32). Installs the log hook on first use.
std::vector<std::string> security_refusals();
// Routes Cyclone's log through the translator (and on to stderr, as before). Idempotent.
void install_security_log();

// The name zeusd reads from a secured writer's partition ("zeus.id.<name>" → "<name>"),
// "" when the partitions carry none.
std::string authenticated_name(const std::vector<std::string>& partitions);

}  // namespace zeus::interface
