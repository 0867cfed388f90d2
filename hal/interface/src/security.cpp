#include "zeus/interface/security.hpp"

#include <fmt/format.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <deque>
#include <mutex>

#include "openssl_util.hpp"
#include "zeus/interface/keys.hpp"

#ifndef ZEUS_DDS_SECURITY_PLUGIN_DIR
#error "ZEUS_DDS_SECURITY_PLUGIN_DIR must name the directory of libdds_security_auth.so"
#endif

namespace zeus::interface {

namespace fs = std::filesystem;
namespace files = identity_files;

namespace {

std::string date_of(const ASN1_TIME* t) {
  std::tm tm{};
  if (ASN1_TIME_to_tm(t, &tm) != 1) return "?";
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return text;
}

std::int64_t unix_of(const ASN1_TIME* t) {
  std::tm tm{};
  if (ASN1_TIME_to_tm(t, &tm) != 1) return 0;
  return static_cast<std::int64_t>(timegm(&tm));
}

struct StoreFree {
  void operator()(X509_STORE* s) const { X509_STORE_free(s); }
};
using StorePtr = std::unique_ptr<X509_STORE, StoreFree>;

StorePtr store_of(const fs::path& ca_pem) {
  StorePtr store(X509_STORE_new());
  const ssl::X509Ptr ca = ssl::read_certificate(ca_pem);
  if (!store || X509_STORE_add_cert(store.get(), ca.get()) != 1) ssl::fail("X509_STORE");
  return store;
}

// Verifies an S/MIME signed document against `ca_pem`; returns the signed text.
std::string verified_document(const fs::path& p7s, const fs::path& ca_pem, std::string_view what) {
  ssl::BioPtr in(BIO_new_file(p7s.c_str(), "r"));
  if (!in) throw SecurityError(fmt::format("{}: cannot read the {}", p7s.string(), what));
  BIO* content = nullptr;
  std::unique_ptr<PKCS7, decltype(&PKCS7_free)> p7(SMIME_read_PKCS7(in.get(), &content),
                                                   PKCS7_free);
  ssl::BioPtr content_owner(content);
  if (!p7) {
    ssl::last_error();
    throw SecurityError(fmt::format(
        "{}: the {} is not an S/MIME signed document (sign it with `openssl smime -sign -text` or "
        "`zeusctl keys`)",
        p7s.string(), what));
  }
  const StorePtr store = store_of(ca_pem);
  ssl::BioPtr out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1) {
    ssl::last_error();
    throw SecurityError(
        fmt::format("{}: the {} is not signed by the permissions CA {} (signed by another CA?)",
                    p7s.string(), what, ca_pem.string()));
  }
  return ssl::bio_text(out.get());
}

// The RDNs of a subject, in a canonical order, for comparing "CN=a,O=b" with "O=b, CN=a".
std::vector<std::string> rdns(std::string_view subject) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= subject.size()) {
    std::size_t end = subject.find_first_of(",/", start);
    if (end == std::string_view::npos) end = subject.size();
    std::string part(subject.substr(start, end - start));
    part.erase(0, part.find_first_not_of(' '));
    part.erase(part.find_last_not_of(' ') + 1);
    if (!part.empty()) out.push_back(part);
    start = end + 1;
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string> granted_subjects(const std::string& permissions) {
  std::vector<std::string> out;
  constexpr std::string_view kOpen = "<subject_name>";
  constexpr std::string_view kClose = "</subject_name>";
  std::size_t at = 0;
  while ((at = permissions.find(kOpen, at)) != std::string::npos) {
    const std::size_t begin = at + kOpen.size();
    const std::size_t end = permissions.find(kClose, begin);
    if (end == std::string::npos) break;
    out.push_back(permissions.substr(begin, end - begin));
    at = end;
  }
  return out;
}

void verify_certificate(X509* cert, const fs::path& dir, const std::string& name) {
  const StorePtr store = store_of(dir / files::kIdentityCa);
  const fs::path crl_path = dir / files::kCrl;
  if (fs::exists(crl_path)) {
    ssl::BioPtr in(BIO_new_file(crl_path.c_str(), "r"));
    std::unique_ptr<X509_CRL, decltype(&X509_CRL_free)> crl(
        in ? PEM_read_bio_X509_CRL(in.get(), nullptr, nullptr, nullptr) : nullptr, X509_CRL_free);
    if (!crl) {
      ssl::last_error();
      throw SecurityError(fmt::format("{}: not a PEM CRL", crl_path.string()));
    }
    X509_STORE_add_crl(store.get(), crl.get());
    X509_STORE_set_flags(store.get(), X509_V_FLAG_CRL_CHECK);
  }
  std::unique_ptr<X509_STORE_CTX, decltype(&X509_STORE_CTX_free)> ctx(X509_STORE_CTX_new(),
                                                                      X509_STORE_CTX_free);
  if (!ctx || X509_STORE_CTX_init(ctx.get(), store.get(), cert, nullptr) != 1) {
    ssl::fail("X509_STORE_CTX");
  }
  if (X509_verify_cert(ctx.get()) == 1) return;
  const int error = X509_STORE_CTX_get_error(ctx.get());
  ssl::last_error();
  const fs::path cert_path = dir / files::kCertificate;
  switch (error) {
    case X509_V_ERR_CERT_HAS_EXPIRED:
      throw SecurityError(fmt::format("{}: the certificate of '{}' expired on {}",
                                      cert_path.string(), name, date_of(X509_get0_notAfter(cert))));
    case X509_V_ERR_CERT_NOT_YET_VALID:
      throw SecurityError(fmt::format("{}: the certificate of '{}' is not valid before {}",
                                      cert_path.string(), name,
                                      date_of(X509_get0_notBefore(cert))));
    case X509_V_ERR_CERT_REVOKED:
      throw SecurityError(fmt::format("{}: the certificate of '{}' is revoked ({})",
                                      cert_path.string(), name, crl_path.string()));
    default:
      throw SecurityError(
          fmt::format("{}: the certificate of '{}' is not signed by the identity CA {} ({})",
                      cert_path.string(), name, (dir / files::kIdentityCa).string(),
                      X509_verify_cert_error_string(error)));
  }
}

std::string plugin(const char* file) {
  return std::string(ZEUS_DDS_SECURITY_PLUGIN_DIR) + "/" + file;
}

std::string file_uri(const fs::path& path) {
  return "file:" + fs::absolute(path).lexically_normal().string();
}

}  // namespace

IdentityInfo check_identity(const fs::path& dir) {
  if (!fs::is_directory(dir)) {
    throw SecurityError(fmt::format(
        "identity {}: no such directory (issue one with `zeusctl keys issue NAME --role ROLE "
        "--ca KEYS`)",
        dir.string()));
  }
  for (const char* f : {files::kIdentityCa, files::kCertificate, files::kPrivateKey,
                        files::kPermissionsCa, files::kGovernance, files::kPermissions}) {
    if (!fs::exists(dir / f)) {
      throw SecurityError(fmt::format("identity {}: {} missing", dir.string(), f));
    }
  }
  try {
    const ssl::X509Ptr cert = ssl::read_certificate(dir / files::kCertificate);
    IdentityInfo info{ssl::common_name(cert.get()), ssl::subject_text(cert.get()),
                      unix_of(X509_get0_notAfter(cert.get()))};
    verify_certificate(cert.get(), dir, info.name);
    const ssl::KeyPtr key = ssl::read_private_key(dir / files::kPrivateKey);
    if (X509_check_private_key(cert.get(), key.get()) != 1) {
      ssl::last_error();
      throw SecurityError(fmt::format("{}: the key is not the one of the certificate {}",
                                      (dir / files::kPrivateKey).string(),
                                      (dir / files::kCertificate).string()));
    }
    verified_document(dir / files::kGovernance, dir / files::kPermissionsCa, "governance");
    const std::string permissions =
        verified_document(dir / files::kPermissions, dir / files::kPermissionsCa, "permissions");
    const auto subjects = granted_subjects(permissions);
    const bool granted = std::any_of(subjects.begin(), subjects.end(),
                                     [&](const auto& s) { return rdns(s) == rdns(info.subject); });
    if (!granted) {
      std::string names;
      for (const auto& s : subjects) names += (names.empty() ? "" : "; ") + s;
      throw SecurityError(fmt::format(
          "{}: the subject {} is not in the permissions (they grant: {})",
          (dir / files::kPermissions).string(), info.subject, names.empty() ? "nobody" : names));
    }
    return info;
  } catch (const keys::KeyError& e) {
    throw SecurityError(e.what());
  }
}

void add_security_properties(dds_qos_t* qos, const fs::path& dir) {
  dds_qset_prop(qos, "dds.sec.auth.library.path", plugin("libdds_security_auth.so").c_str());
  dds_qset_prop(qos, "dds.sec.auth.library.init", "init_authentication");
  dds_qset_prop(qos, "dds.sec.auth.library.finalize", "finalize_authentication");
  dds_qset_prop(qos, "dds.sec.crypto.library.path", plugin("libdds_security_crypto.so").c_str());
  dds_qset_prop(qos, "dds.sec.crypto.library.init", "init_crypto");
  dds_qset_prop(qos, "dds.sec.crypto.library.finalize", "finalize_crypto");
  dds_qset_prop(qos, "dds.sec.access.library.path", plugin("libdds_security_ac.so").c_str());
  dds_qset_prop(qos, "dds.sec.access.library.init", "init_access_control");
  dds_qset_prop(qos, "dds.sec.access.library.finalize", "finalize_access_control");
  dds_qset_prop(qos, "dds.sec.auth.identity_ca", file_uri(dir / files::kIdentityCa).c_str());
  dds_qset_prop(qos, "dds.sec.auth.identity_certificate",
                file_uri(dir / files::kCertificate).c_str());
  dds_qset_prop(qos, "dds.sec.auth.private_key", file_uri(dir / files::kPrivateKey).c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions_ca",
                file_uri(dir / files::kPermissionsCa).c_str());
  dds_qset_prop(qos, "dds.sec.access.governance", file_uri(dir / files::kGovernance).c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions", file_uri(dir / files::kPermissions).c_str());
  if (fs::exists(dir / files::kCrl)) {
    dds_qset_prop(qos, "org.eclipse.cyclonedds.sec.auth.crl", file_uri(dir / files::kCrl).c_str());
  }
}

std::string authenticated_name(const std::vector<std::string>& partitions) {
  const std::string_view prefix = keys::kPartitionPrefix;
  for (const auto& p : partitions) {
    if (p.size() > prefix.size() && p.compare(0, prefix.size(), prefix) == 0) {
      return p.substr(prefix.size());
    }
  }
  return {};
}

}  // namespace zeus::interface
