// What Cyclone logs when it refuses a peer, translated into one sentence naming the cause (the
// lines are Cyclone 0.10.2's own, as its plugins print them).
#include <gtest/gtest.h>

#include "zeus/interface/keys.hpp"
#include "zeus/interface/security.hpp"

namespace zeus::interface {
namespace {

TEST(SecurityLog, CertificateOfAnotherCaNamesThePeer) {
  EXPECT_EQ(translate_security_log(
                "Begin handshake reply failed: Certificate not valid: error: certificate "
                "signature failure; subject: /O=zeus/CN=mallory(code: 200)"),
            "DDS Security refused 'mallory': its certificate is not signed by this "
            "participant's identity CA (a certificate of another CA)");
}

TEST(SecurityLog, PermissionsOfAnotherCa) {
  EXPECT_EQ(translate_security_log(
                "Could not get remote participant e4c9224c:cab4551e:52793c38:1c1 permissions "
                "from plugin: Failed to parse PKCS7 SMIME document: ...:PKCS7_verify:certificate "
                "verify error:../crypto/pkcs7/pk7_smime.c:291:Verify error: self-signed "
                "certificate\n(code: 127)"),
            "DDS Security refused participant e4c9224c:cab4551e:52793c38:1c1: its permissions "
            "are not signed by this participant's permissions CA (permissions signed by "
            "another CA)");
}

TEST(SecurityLog, GovernanceMismatch) {
  EXPECT_EQ(translate_security_log(
                "match remote_participant e4c9224c:cab4b781:555b70ac:1c1 with participant "
                "d1621075:79ddd5e4:77135184:1c1 security_attributes mismatch: "
                "0x80000006.0x80000004 - 0x80000006.0x80000006"),
            "DDS Security refused participant e4c9224c:cab4b781:555b70ac:1c1: its governance "
            "differs from this participant's (every participant of a car needs the same "
            "governance.p7s)");
}

TEST(SecurityLog, ExpiredAndRevoked) {
  EXPECT_NE(translate_security_log("Certificate expired").find("its certificate has expired"),
            std::string::npos);
  EXPECT_NE(translate_security_log("Certificate not valid: error: certificate revoked; subject: "
                                   "/O=zeus/CN=ivan(code: 200)"),
            "");
  EXPECT_EQ(translate_security_log("Certificate not valid: error: certificate revoked; subject: "
                                   "/O=zeus/CN=ivan(code: 200)"),
            "DDS Security refused 'ivan': its certificate is revoked (crl.pem)");
}

TEST(SecurityLog, OtherLinesAreNoRefusal) {
  EXPECT_EQ(translate_security_log("Failed to find a free participant index for domain 3"), "");
  EXPECT_EQ(translate_security_log(""), "");
}

TEST(SecurityLog, AuthenticatedNameComesFromTheIdentityPartitionOnly) {
  EXPECT_EQ(authenticated_name({"other", keys::partition_of("alice")}), "alice");
  EXPECT_EQ(authenticated_name({"zeus.id."}), "");
  EXPECT_EQ(authenticated_name({}), "");
  EXPECT_EQ(keys::partition_of("alice"), "zeus.id.alice");
}

}  // namespace
}  // namespace zeus::interface
