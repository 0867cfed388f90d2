#include "openssl_util.hpp"

#include <fmt/format.h>
#include <openssl/err.h>
#include <openssl/pem.h>

#include "zeus/interface/keys.hpp"

namespace zeus::interface::ssl {

std::string last_error() {
  std::string text;
  while (const unsigned long code = ERR_get_error()) {
    char buffer[256];
    ERR_error_string_n(code, buffer, sizeof buffer);
    if (!text.empty()) text += "; ";
    text += buffer;
  }
  return text;
}

void fail(std::string_view what) {
  const std::string reason = last_error();
  throw keys::KeyError(reason.empty() ? std::string(what) : fmt::format("{}: {}", what, reason));
}

std::string bio_text(BIO* bio) {
  char* data = nullptr;
  const long size = BIO_get_mem_data(bio, &data);
  return size > 0 ? std::string(data, static_cast<std::size_t>(size)) : std::string();
}

X509Ptr read_certificate(const std::filesystem::path& pem) {
  BioPtr in(BIO_new_file(pem.c_str(), "r"));
  if (!in) fail(fmt::format("{}: cannot read", pem.string()));
  X509Ptr cert(PEM_read_bio_X509(in.get(), nullptr, nullptr, nullptr));
  if (!cert) fail(fmt::format("{}: not a PEM certificate", pem.string()));
  return cert;
}

KeyPtr read_private_key(const std::filesystem::path& pem) {
  BioPtr in(BIO_new_file(pem.c_str(), "r"));
  if (!in) fail(fmt::format("{}: cannot read", pem.string()));
  KeyPtr key(PEM_read_bio_PrivateKey(in.get(), nullptr, nullptr, nullptr));
  if (!key) fail(fmt::format("{}: not a PEM private key (or it needs a password)", pem.string()));
  return key;
}

std::string subject_text(X509* cert) {
  BioPtr out(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(out.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  return bio_text(out.get());
}

std::string common_name(X509* cert) {
  X509_NAME* name = X509_get_subject_name(cert);
  const int index = X509_NAME_get_index_by_NID(name, NID_commonName, -1);
  if (index < 0) return {};
  const ASN1_STRING* data = X509_NAME_ENTRY_get_data(X509_NAME_get_entry(name, index));
  return std::string(reinterpret_cast<const char*>(ASN1_STRING_get0_data(data)),
                     static_cast<std::size_t>(ASN1_STRING_length(data)));
}

}  // namespace zeus::interface::ssl
