// Owning pointers and readers over libcrypto objects, shared by the key tools and the identity
// checks. Failures throw keys::KeyError with libcrypto's own reason appended.
#pragma once

#include <openssl/bio.h>
#include <openssl/evp.h>
#include <openssl/x509.h>

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

namespace zeus::interface::ssl {

struct BioFree {
  void operator()(BIO* b) const { BIO_free_all(b); }
};
struct KeyFree {
  void operator()(EVP_PKEY* k) const { EVP_PKEY_free(k); }
};
struct X509Free {
  void operator()(X509* x) const { X509_free(x); }
};
using BioPtr = std::unique_ptr<BIO, BioFree>;
using KeyPtr = std::unique_ptr<EVP_PKEY, KeyFree>;
using X509Ptr = std::unique_ptr<X509, X509Free>;

[[noreturn]] void fail(std::string_view what);
// libcrypto's queued error text ("" if none), clearing the queue.
std::string last_error();
std::string bio_text(BIO* bio);
X509Ptr read_certificate(const std::filesystem::path& pem);
KeyPtr read_private_key(const std::filesystem::path& pem);
// "CN=alice,O=zeus" style (RFC 2253 order reversed to how zeus writes it: most specific first).
std::string subject_text(X509* cert);
// The certificate's common name.
std::string common_name(X509* cert);

}  // namespace zeus::interface::ssl
