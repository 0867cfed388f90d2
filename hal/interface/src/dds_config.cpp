#include "zeus/interface/dds_config.hpp"

#include <fmt/format.h>
#include <malloc.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <set>

#include "zeus/interface/qos.hpp"
#include "zeus/interface/security.hpp"

namespace zeus::interface {

DdsError::DdsError(std::string_view what, dds_return_t code)
    : hal::ConfigError(fmt::format("{}: {}", what, dds_strretcode(code))), code_(code) {}

namespace {

constexpr const char* kReceiveBufferWish = "32MB";
constexpr const char* kSendBufferWish = "8MB";
constexpr int kMmapThreshold = 32 << 20;   // glibc's maximum: samples up to 32 MiB stay on the heap
constexpr int kTrimThreshold = 256 << 20;  // return memory to the kernel only beyond this

// Large messages and fragments: loopback's MTU is 64 KiB, so a 2 MB cloud is ~35 datagrams
// instead of ~1500 at Cyclone's defaults. Socket buffers: a whole image (6.9 MB) must fit in
// the receive buffer while the receive thread is busy. The kernel caps the request at
// net.core.rmem_max; Cyclone treats `max` as a wish (it continues with what it got) but `min`
// as a requirement (dds_create_participant fails when the kernel grants less), so the size
// goes in `max` and `min` stays Cyclone's soft default: it must start on any kernel.
std::string common_tail(unsigned max_participant_index, std::string_view peers_xml,
                        std::string_view sizes_xml) {
  return fmt::format(
      "<AllowMulticast>false</AllowMulticast>{}</General>"
      "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
      "<MaxAutoParticipantIndex>{}</MaxAutoParticipantIndex>"
      "<Peers>{}</Peers></Discovery>"
      // Warnings go to stderr: without OutputFile Cyclone writes cyclonedds.log into the cwd.
      "<Internal><SocketReceiveBufferSize min=\"default\" max=\"{}\"/>"
      "<SocketSendBufferSize min=\"default\" max=\"{}\"/></Internal>"
      "<Tracing><Verbosity>warning</Verbosity><OutputFile>stderr</OutputFile></Tracing>"
      "</Domain></CycloneDDS>",
      sizes_xml, max_participant_index, peers_xml, kReceiveBufferWish, kSendBufferWish);
}

// Every multi-MB sample is a fresh allocation in Cyclone (reassembly, deserialisation,
// serialisation). With glibc's defaults the heap is trimmed or mmap'd anew each time, so every
// copy page-faults in 1700 fresh pages: a 6.9 MB image round trip went from 890 ms (and 85%
// lost) to 18 ms with the heap kept. A user who tuned malloc themselves keeps their settings.
void keep_heap_for_large_samples() {
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables != nullptr && std::strstr(tunables, "glibc.malloc.") != nullptr) return;
  mallopt(M_MMAP_THRESHOLD, kMmapThreshold);
  mallopt(M_TRIM_THRESHOLD, kTrimThreshold);
}

}  // namespace

std::string loopback_config_xml(unsigned max_participant_index) {
  return "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain Id=\"any\"><General>"
         "<Interfaces><NetworkInterface name=\"lo\"/></Interfaces>" +
         common_tail(max_participant_index, "<Peer Address=\"127.0.0.1\"/>",
                     "<MaxMessageSize>65500B</MaxMessageSize><FragmentSize>62000B</FragmentSize>");
}

std::string two_host_config_xml(std::string_view interface, const std::vector<std::string>& peers,
                                unsigned max_participant_index) {
  std::string peers_xml;
  for (const auto& peer : peers) peers_xml += fmt::format("<Peer Address=\"{}\"/>", peer);
  // Real links have a 1500 B MTU: keep Cyclone's default message and fragment sizes there.
  return fmt::format(
             "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain Id=\"any\"><General>"
             "<Interfaces><NetworkInterface name=\"{}\"/></Interfaces>",
             interface) +
         common_tail(max_participant_index, peers_xml, "");
}

std::uint32_t domain_from_env(std::uint32_t fallback) {
  const char* text = std::getenv("ZEUS_DDS_DOMAIN");
  if (text == nullptr || *text == '\0') return fallback;
  char* end = nullptr;
  errno = 0;
  const unsigned long value = std::strtoul(text, &end, 10);
  if (errno != 0 || *end != '\0' || value > 230) {
    throw std::invalid_argument(
        fmt::format("ZEUS_DDS_DOMAIN='{}': expected a domain id 0..230", text));
  }
  return static_cast<std::uint32_t>(value);
}

std::string identity_from_env() {
  const char* dir = std::getenv("ZEUS_IDENTITY");
  return dir != nullptr ? std::string(dir) : std::string();
}

bool user_config_present() {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  return uri != nullptr && *uri != '\0';
}

dds_entity_t create_participant(const DdsConfig& config) {
  if (config.domain_id > 230) {
    throw std::invalid_argument(
        fmt::format("DDS domain id {} out of range 0..230", config.domain_id));
  }
  // A domain's configuration is fixed by whoever creates it first in this process; remember
  // which we created so a second participant (client + daemon side in one test) just joins.
  static std::mutex mutex;
  static std::set<std::uint32_t> created;
  static std::once_flag heap_tuned;
  std::call_once(heap_tuned, keep_heap_for_large_samples);
  {
    std::lock_guard lock(mutex);
    if (!user_config_present() && !created.contains(config.domain_id)) {
      const std::string xml = config.config_xml.empty() ? loopback_config_xml() : config.config_xml;
      const dds_entity_t domain = dds_create_domain(config.domain_id, xml.c_str());
      // PRECONDITION_NOT_MET: the domain already exists (created by other code); join it.
      if (domain < 0 && domain != DDS_RETCODE_PRECONDITION_NOT_MET) {
        throw DdsError(fmt::format("dds_create_domain {}", config.domain_id), domain);
      }
      created.insert(config.domain_id);
    }
  }
  if (config.identity.empty()) {
    const dds_entity_t participant = dds_create_participant(config.domain_id, nullptr, nullptr);
    if (participant < 0) {
      throw DdsError(fmt::format("dds_create_participant on domain {}", config.domain_id),
                     participant);
    }
    return participant;
  }
  const IdentityInfo info = check_identity(config.identity);
  install_security_log();
  const std::size_t refusals_before = security_refusals().size();
  QosPtr qos(dds_create_qos());
  add_security_properties(qos.get(), config.identity);
  const dds_entity_t participant = dds_create_participant(config.domain_id, qos.get(), nullptr);
  if (participant < 0) {
    const auto refusals = security_refusals();
    std::string why;
    for (std::size_t i = refusals_before; i < refusals.size(); ++i) why += "; " + refusals[i];
    throw DdsError(fmt::format("secured participant '{}' ({}) on domain {}{}", info.name,
                               config.identity, config.domain_id, why),
                   participant);
  }
  return participant;
}

}  // namespace zeus::interface
