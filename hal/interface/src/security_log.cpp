#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <deque>
#include <mutex>

#include "zeus/interface/dds_config.hpp"
#include "zeus/interface/security.hpp"

namespace zeus::interface {

namespace {

constexpr std::size_t kMaxRefusals = 32;

struct RefusalLog {
  std::mutex mutex;
  std::deque<std::string> refusals;
};

RefusalLog& refusal_log() {
  static RefusalLog log;
  return log;
}

// With zeus's configuration Cyclone's trace (verbosity warning, to stderr) still prints the
// line; a user's CYCLONEDDS_URI may trace elsewhere or not at all, so then it is printed here.
void on_cyclone_log(void*, const dds_log_data_t* data) {
  if (user_config_present()) std::fwrite(data->message, 1, data->size, stderr);
  std::string sentence = translate_security_log(std::string_view(data->message, data->size));
  if (sentence.empty()) return;
  RefusalLog& log = refusal_log();
  std::lock_guard lock(log.mutex);
  if (std::find(log.refusals.begin(), log.refusals.end(), sentence) != log.refusals.end()) return;
  if (log.refusals.size() >= kMaxRefusals) log.refusals.pop_front();
  log.refusals.push_back(std::move(sentence));
}

bool contains(std::string_view line, std::string_view what) {
  return line.find(what) != std::string_view::npos;
}

// The peer a line is about: the certificate subject if Cyclone printed one, else its GUID.
std::string peer_of(std::string_view line) {
  if (const std::size_t at = line.find("subject: "); at != std::string_view::npos) {
    std::string_view rest = line.substr(at + 9);
    rest = rest.substr(0, rest.find_first_of("( \n"));
    std::string subject(rest);
    if (const std::size_t cn = subject.find("CN="); cn != std::string::npos) {
      return "'" + subject.substr(cn + 3, subject.find('/', cn) - cn - 3) + "'";
    }
    return subject;
  }
  for (std::string_view key :
       {"remote participant ", "Remote secure participant ", "match remote_participant "}) {
    if (const std::size_t at = line.find(key); at != std::string_view::npos) {
      std::string_view rest = line.substr(at + key.size());
      return "participant " + std::string(rest.substr(0, rest.find(' ')));
    }
  }
  return "a participant";
}

}  // namespace

std::string translate_security_log(std::string_view line) {
  const std::string peer = peer_of(line);
  if (contains(line, "Certificate expired") || contains(line, "certificate has expired")) {
    return fmt::format("DDS Security refused {}: its certificate has expired", peer);
  }
  if (contains(line, "certificate is not yet valid")) {
    return fmt::format("DDS Security refused {}: its certificate is not valid yet", peer);
  }
  if (contains(line, "certificate revoked")) {
    return fmt::format("DDS Security refused {}: its certificate is revoked (crl.pem)", peer);
  }
  if (contains(line, "Certificate not valid") || contains(line, "Certificate verify failed")) {
    return fmt::format(
        "DDS Security refused {}: its certificate is not signed by this participant's identity "
        "CA (a certificate of another CA)",
        peer);
  }
  if (contains(line, "permissions from plugin") || contains(line, "permissions document")) {
    if (contains(line, "Verify error") || contains(line, "PKCS7")) {
      return fmt::format(
          "DDS Security refused {}: its permissions are not signed by this participant's "
          "permissions CA (permissions signed by another CA)",
          peer);
    }
    return fmt::format("DDS Security refused {}: its permissions are not valid ({})", peer,
                       line.substr(0, std::min<std::size_t>(line.find('\n'), 160)));
  }
  if (contains(line, "security_attributes mismatch")) {
    return fmt::format(
        "DDS Security refused {}: its governance differs from this participant's (every "
        "participant of a car needs the same governance.p7s)",
        peer);
  }
  if (contains(line, "subject") && contains(line, "grant")) {
    return fmt::format("DDS Security refused {}: its subject is not in its permissions", peer);
  }
  return {};
}

void install_security_log() {
  static std::once_flag once;
  std::call_once(once, [] { dds_set_log_sink(&on_cyclone_log, nullptr); });
}

std::vector<std::string> security_refusals() {
  RefusalLog& log = refusal_log();
  std::lock_guard lock(log.mutex);
  return {log.refusals.begin(), log.refusals.end()};
}

}  // namespace zeus::interface
