// Certificates, CRL and S/MIME signatures through libcrypto.
#include "zeus/interface/keys.hpp"

#include <fmt/format.h>
#include <openssl/bn.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/rand.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include <chrono>
#include <fstream>
#include <memory>
#include <sstream>

#include "openssl_util.hpp"
#include "zeus/interface/security.hpp"
#include "zeus/interface/topics.hpp"

namespace zeus::interface::keys {

namespace fs = std::filesystem;
using ssl::BioPtr;
using ssl::KeyPtr;
using ssl::X509Ptr;

const char* to_string(Role role) {
  switch (role) {
    case Role::kZeusd:
      return "zeusd";
    case Role::kCommander:
      return "commander";
    case Role::kObserver:
      return "observer";
  }
  return "?";
}

std::optional<Role> parse_role(std::string_view text) {
  for (Role r : {Role::kZeusd, Role::kCommander, Role::kObserver}) {
    if (text == to_string(r)) return r;
  }
  return std::nullopt;
}

const char* to_string(Protection protection) {
  switch (protection) {
    case Protection::kNone:
      return "none";
    case Protection::kSign:
      return "sign";
    case Protection::kEncrypt:
      return "encrypt";
  }
  return "?";
}

std::optional<Protection> parse_protection(std::string_view text) {
  for (Protection p : {Protection::kNone, Protection::kSign, Protection::kEncrypt}) {
    if (text == to_string(p)) return p;
  }
  return std::nullopt;
}

Validity validity_for_days(int days) {
  const std::int64_t now = std::chrono::duration_cast<std::chrono::seconds>(
                               std::chrono::system_clock::now().time_since_epoch())
                               .count();
  return Validity{now - 60, now + static_cast<std::int64_t>(days) * 86400};
}

namespace {

using ssl::fail;

constexpr const char* kIdentityCa = "identity_ca.pem";
constexpr const char* kIdentityCaKey = "identity_ca_key.pem";
constexpr const char* kPermissionsCa = "permissions_ca.pem";
constexpr const char* kPermissionsCaKey = "permissions_ca_key.pem";
constexpr const char* kCrl = "crl.pem";

void write_file(const fs::path& path, std::string_view text, bool secret = false) {
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) throw KeyError(fmt::format("{}: cannot write", path.string()));
    out << text;
    if (!out.flush()) throw KeyError(fmt::format("{}: write failed", path.string()));
  }
  if (secret) fs::permissions(path, fs::perms::owner_read | fs::perms::owner_write);
}

KeyPtr new_key() {
  KeyPtr key(EVP_EC_gen("prime256v1"));
  if (!key) fail("EC P-256 key generation");
  return key;
}

void add_extension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value);
  if (ext == nullptr) fail(fmt::format("certificate extension {}", value));
  const int ok = X509_add_ext(cert, ext, -1);
  X509_EXTENSION_free(ext);
  if (ok != 1) fail("X509_add_ext");
}

void set_random_serial(X509* cert) {
  std::unique_ptr<BIGNUM, decltype(&BN_free)> bn(BN_new(), BN_free);
  if (!bn || BN_rand(bn.get(), 63, BN_RAND_TOP_ANY, BN_RAND_BOTTOM_ANY) != 1) fail("BN_rand");
  if (BN_to_ASN1_INTEGER(bn.get(), X509_get_serialNumber(cert)) == nullptr) fail("serial");
}

// A certificate for `key`, named by `common_name`; self-signed when issuer is null.
X509Ptr make_certificate(const std::string& common_name, EVP_PKEY* key, const Validity& validity,
                         bool is_ca, X509* issuer, EVP_PKEY* issuer_key) {
  X509Ptr cert(X509_new());
  if (!cert || X509_set_version(cert.get(), 2) != 1) fail("X509_new");
  set_random_serial(cert.get());
  if (ASN1_TIME_set(X509_getm_notBefore(cert.get()), validity.not_before_s) == nullptr ||
      ASN1_TIME_set(X509_getm_notAfter(cert.get()), validity.not_after_s) == nullptr) {
    fail("certificate validity");
  }
  X509_NAME* name = X509_get_subject_name(cert.get());
  X509_NAME_add_entry_by_txt(name, "O", MBSTRING_ASC,
                             reinterpret_cast<const unsigned char*>("zeus"), -1, -1, 0);
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_ASC,
                             reinterpret_cast<const unsigned char*>(common_name.c_str()), -1, -1,
                             0);
  X509* signer = issuer != nullptr ? issuer : cert.get();
  if (X509_set_issuer_name(cert.get(), X509_get_subject_name(signer)) != 1 ||
      X509_set_pubkey(cert.get(), key) != 1) {
    fail("certificate names");
  }
  add_extension(cert.get(), signer, NID_basic_constraints,
                is_ca ? "critical,CA:TRUE" : "critical,CA:FALSE");
  add_extension(cert.get(), signer, NID_key_usage,
                is_ca ? "critical,keyCertSign,cRLSign,digitalSignature"
                      : "critical,digitalSignature,keyAgreement");
  add_extension(cert.get(), signer, NID_subject_key_identifier, "hash");
  if (X509_sign(cert.get(), issuer_key != nullptr ? issuer_key : key, EVP_sha256()) <= 0) {
    fail("X509_sign");
  }
  return cert;
}

std::string pem_of(X509* cert) {
  BioPtr out(BIO_new(BIO_s_mem()));
  if (PEM_write_bio_X509(out.get(), cert) != 1) fail("PEM_write_bio_X509");
  return ssl::bio_text(out.get());
}

std::string pem_of(EVP_PKEY* key) {
  BioPtr out(BIO_new(BIO_s_mem()));
  if (PEM_write_bio_PrivateKey(out.get(), key, nullptr, nullptr, 0, nullptr, nullptr) != 1) {
    fail("PEM_write_bio_PrivateKey");
  }
  return ssl::bio_text(out.get());
}

using CrlPtr = std::unique_ptr<X509_CRL, decltype(&X509_CRL_free)>;

// Signs a CRL listing `revoked` (taken over) plus the entries of `previous`.
void write_crl(const fs::path& dir, X509_CRL* previous, ASN1_INTEGER* newly_revoked) {
  const X509Ptr ca = ssl::read_certificate(dir / kIdentityCa);
  const KeyPtr ca_key = ssl::read_private_key(dir / kIdentityCaKey);
  CrlPtr crl(X509_CRL_new(), X509_CRL_free);
  if (!crl || X509_CRL_set_version(crl.get(), 1) != 1 ||
      X509_CRL_set_issuer_name(crl.get(), X509_get_subject_name(ca.get())) != 1) {
    fail("X509_CRL_new");
  }
  const Validity now = validity_for_days(3650);
  std::unique_ptr<ASN1_TIME, decltype(&ASN1_TIME_free)> last(
      ASN1_TIME_set(nullptr, now.not_before_s + 60), ASN1_TIME_free);
  std::unique_ptr<ASN1_TIME, decltype(&ASN1_TIME_free)> next(
      ASN1_TIME_set(nullptr, now.not_after_s), ASN1_TIME_free);
  X509_CRL_set1_lastUpdate(crl.get(), last.get());
  X509_CRL_set1_nextUpdate(crl.get(), next.get());
  if (previous != nullptr) {
    const STACK_OF(X509_REVOKED)* entries = X509_CRL_get_REVOKED(previous);
    for (int i = 0; i < sk_X509_REVOKED_num(entries); ++i) {
      X509_REVOKED* copy = X509_REVOKED_dup(sk_X509_REVOKED_value(entries, i));
      if (copy == nullptr || X509_CRL_add0_revoked(crl.get(), copy) != 1) fail("CRL entry");
    }
  }
  if (newly_revoked != nullptr) {
    X509_REVOKED* entry = X509_REVOKED_new();
    if (entry == nullptr || X509_REVOKED_set_serialNumber(entry, newly_revoked) != 1 ||
        X509_REVOKED_set_revocationDate(entry, last.get()) != 1 ||
        X509_CRL_add0_revoked(crl.get(), entry) != 1) {
      fail("CRL entry");
    }
  }
  X509_CRL_sort(crl.get());
  if (X509_CRL_sign(crl.get(), ca_key.get(), EVP_sha256()) <= 0) fail("X509_CRL_sign");
  BioPtr out(BIO_new(BIO_s_mem()));
  if (PEM_write_bio_X509_CRL(out.get(), crl.get()) != 1) fail("PEM_write_bio_X509_CRL");
  write_file(dir / kCrl, ssl::bio_text(out.get()));
}

void require_name(std::string_view name) {
  if (!topics::is_valid_device_name(name)) {
    throw KeyError(fmt::format("identity name '{}': expected [a-z][a-z0-9_]* (at most 64)", name));
  }
}

void require_keys_dir(const fs::path& dir) {
  for (const char* f : {kIdentityCa, kIdentityCaKey, kPermissionsCa, kPermissionsCaKey, kCrl}) {
    if (!fs::exists(dir / f)) {
      throw KeyError(
          fmt::format("{}: not a keys directory ({} missing; create one with "
                      "`zeusctl keys init {}`)",
                      dir.string(), f, dir.string()));
    }
  }
}

std::string governance_name(Protection sensors, const char* ext) {
  return fmt::format("governance-{}.{}", to_string(sensors), ext);
}

}  // namespace

std::string sign_smime(std::string_view document, const fs::path& cert_pem,
                       const fs::path& key_pem) {
  const X509Ptr cert = ssl::read_certificate(cert_pem);
  const KeyPtr key = ssl::read_private_key(key_pem);
  BioPtr in(BIO_new_mem_buf(document.data(), static_cast<int>(document.size())));
  const int flags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  std::unique_ptr<PKCS7, decltype(&PKCS7_free)> p7(
      PKCS7_sign(cert.get(), key.get(), nullptr, in.get(), flags), PKCS7_free);
  if (!p7) fail("PKCS7_sign");
  BioPtr out(BIO_new(BIO_s_mem()));
  if (SMIME_write_PKCS7(out.get(), p7.get(), in.get(), flags) != 1) fail("SMIME_write_PKCS7");
  return ssl::bio_text(out.get());
}

void init(const fs::path& dir, int ca_days) {
  if (fs::exists(dir / kIdentityCa) || fs::exists(dir / kPermissionsCa)) {
    throw KeyError(fmt::format("{}: already holds a CA; refusing to replace it", dir.string()));
  }
  if (ca_days < 1) throw KeyError(fmt::format("--days {}: expected at least 1", ca_days));
  fs::create_directories(dir);
  fs::permissions(dir, fs::perms::owner_all);
  const Validity validity = validity_for_days(ca_days);
  for (const auto& [cert_file, key_file, cn] :
       {std::tuple{kIdentityCa, kIdentityCaKey, "zeus identity CA"},
        std::tuple{kPermissionsCa, kPermissionsCaKey, "zeus permissions CA"}}) {
    const KeyPtr key = new_key();
    const X509Ptr cert = make_certificate(cn, key.get(), validity, true, nullptr, nullptr);
    write_file(dir / key_file, pem_of(key.get()), /*secret=*/true);
    write_file(dir / cert_file, pem_of(cert.get()));
  }
  for (Protection p : {Protection::kNone, Protection::kSign, Protection::kEncrypt}) {
    const std::string xml = governance_xml(p);
    write_file(dir / governance_name(p, "xml"), xml);
    write_file(dir / governance_name(p, "p7s"),
               sign_smime(xml, dir / kPermissionsCa, dir / kPermissionsCaKey));
  }
  write_crl(dir, nullptr, nullptr);
}

fs::path issue(const fs::path& dir, std::string_view name, const IssueOptions& options) {
  require_name(name);
  require_keys_dir(dir);
  if (options.validity.not_after_s <= options.validity.not_before_s) {
    throw KeyError(fmt::format("identity '{}': validity ends before it starts", name));
  }
  const fs::path out = dir / "identities" / std::string(name);
  fs::remove_all(out);
  fs::create_directories(out);
  fs::permissions(out, fs::perms::owner_all);
  const X509Ptr ca = ssl::read_certificate(dir / kIdentityCa);
  const KeyPtr ca_key = ssl::read_private_key(dir / kIdentityCaKey);
  const KeyPtr key = new_key();
  const X509Ptr cert = make_certificate(std::string(name), key.get(), options.validity, false,
                                        ca.get(), ca_key.get());
  write_file(out / identity_files::kPrivateKey, pem_of(key.get()), /*secret=*/true);
  write_file(out / identity_files::kCertificate, pem_of(cert.get()));
  const std::string permissions = permissions_xml(name, options.role, options.validity);
  write_file(out / "permissions.xml", permissions);
  write_file(out / identity_files::kPermissions,
             sign_smime(permissions, dir / kPermissionsCa, dir / kPermissionsCaKey));
  fs::copy_file(dir / governance_name(options.sensors, "p7s"), out / identity_files::kGovernance);
  fs::copy_file(dir / kIdentityCa, out / identity_files::kIdentityCa);
  fs::copy_file(dir / kPermissionsCa, out / identity_files::kPermissionsCa);
  fs::copy_file(dir / kCrl, out / identity_files::kCrl);
  return out;
}

void revoke(const fs::path& dir, std::string_view name) {
  require_name(name);
  require_keys_dir(dir);
  const fs::path identities = dir / "identities";
  const fs::path cert_path = identities / std::string(name) / identity_files::kCertificate;
  if (!fs::exists(cert_path)) {
    throw KeyError(fmt::format("{}: no identity '{}' was issued here ({} missing)", dir.string(),
                               name, cert_path.string()));
  }
  const X509Ptr cert = ssl::read_certificate(cert_path);
  BioPtr in(BIO_new_file((dir / kCrl).c_str(), "r"));
  if (!in) fail((dir / kCrl).string());
  CrlPtr previous(PEM_read_bio_X509_CRL(in.get(), nullptr, nullptr, nullptr), X509_CRL_free);
  if (!previous) fail(fmt::format("{}: not a PEM CRL", (dir / kCrl).string()));
  write_crl(dir, previous.get(), X509_get_serialNumber(cert.get()));
  for (const auto& entry : fs::directory_iterator(identities)) {
    if (entry.is_directory()) {
      fs::copy_file(dir / kCrl, entry.path() / identity_files::kCrl,
                    fs::copy_options::overwrite_existing);
    }
  }
}

}  // namespace zeus::interface::keys
