// The governance and permissions documents (DDS Security 1.1, omg_shared_ca_*.xsd), as text.
#include <fmt/format.h>

#include <ctime>

#include "zeus/interface/keys.hpp"
#include "zeus/interface/topics.hpp"

namespace zeus::interface::keys {

namespace {

const char* kind_of(Protection protection) {
  switch (protection) {
    case Protection::kNone:
      return "NONE";
    case Protection::kSign:
      return "SIGN";
    case Protection::kEncrypt:
      return "ENCRYPT";
  }
  return "ENCRYPT";
}

std::string topic_rule(std::string_view expression, Protection protection) {
  const char* kind = kind_of(protection);
  return fmt::format(
      "      <topic_rule>\n"
      "        <topic_expression>{}</topic_expression>\n"
      "        <enable_discovery_protection>true</enable_discovery_protection>\n"
      "        <enable_liveliness_protection>true</enable_liveliness_protection>\n"
      "        <enable_read_access_control>true</enable_read_access_control>\n"
      "        <enable_write_access_control>true</enable_write_access_control>\n"
      "        <metadata_protection_kind>{}</metadata_protection_kind>\n"
      "        <data_protection_kind>{}</data_protection_kind>\n"
      "      </topic_rule>\n",
      expression, kind, kind);
}

std::string iso_time(std::int64_t unix_s) {
  const std::time_t t = static_cast<std::time_t>(unix_s);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &tm);
  return text;
}

std::string topics_xml(std::initializer_list<const char*> topics) {
  std::string out = "<topics>";
  for (const char* t : topics) out += fmt::format("<topic>{}</topic>", t);
  return out + "</topics>";
}

constexpr const char* kDomains =
    "<domains><id_range><min>0</min><max>230</max></id_range></domains>";

}  // namespace

std::string partition_of(std::string_view name) {
  return std::string(kPartitionPrefix) + std::string(name);
}

std::string subject_of(std::string_view name) {
  return fmt::format("CN={},O=zeus", name);
}

// Only authenticated participants join; discovery and liveliness of every protected topic are
// encrypted (SPDP, the participant announcement, stays clear text by the standard). The
// control plane is encrypted whatever the sensors get; the last rule covers any other topic.
std::string governance_xml(Protection sensors) {
  std::string rules;
  for (const char* t : {topics::kCommand, topics::kRequest, topics::kReply, topics::kHeartbeat,
                        topics::kVehicleState, topics::kSupervisorStatus, topics::kTfStatic}) {
    rules += topic_rule(t, Protection::kEncrypt);
  }
  for (const char* t : {"rt/zeus/lidar/*", "rt/zeus/camera/*", "rt/zeus/gnss/*", "rt/zeus/imu/*"}) {
    rules += topic_rule(t, sensors);
  }
  rules += topic_rule("*", Protection::kEncrypt);
  return fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
      "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
      "omg_shared_ca_governance.xsd\">\n"
      "  <domain_access_rules>\n"
      "    <domain_rule>\n"
      "      {}\n"
      "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
      "      <enable_join_access_control>true</enable_join_access_control>\n"
      "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
      "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
      "      <rtps_protection_kind>NONE</rtps_protection_kind>\n"
      "      <topic_access_rules>\n{}"
      "      </topic_access_rules>\n"
      "    </domain_rule>\n"
      "  </domain_access_rules>\n"
      "</dds>\n",
      kDomains, rules);
}

std::string permissions_xml(std::string_view name, Role role, const Validity& validity) {
  const std::string partitions =
      fmt::format("<partitions><partition>{}</partition></partitions>", partition_of(name));
  std::string rules;
  switch (role) {
    case Role::kZeusd:
      // It also reads back what it publishes: zeusd's MCAP recorder (--record-mcap) joins the
      // secured domain with zeusd's own identity.
      rules = fmt::format(
          "<publish>{}</publish><publish>{}</publish>"
          "<subscribe>{}<partitions><partition>{}*</partition></partitions></subscribe>"
          "<subscribe>{}</subscribe>",
          topics_xml({topics::kVehicleState, topics::kSupervisorStatus, topics::kReply,
                      topics::kTfStatic}),
          topics_xml({"rt/zeus/lidar/*", "rt/zeus/camera/*", "rt/zeus/gnss/*", "rt/zeus/imu/*"}),
          topics_xml({topics::kCommand, topics::kRequest, topics::kHeartbeat}), kPartitionPrefix,
          topics_xml({topics::kVehicleState, topics::kSupervisorStatus, topics::kReply,
                      topics::kTfStatic, "rt/zeus/lidar/*", "rt/zeus/camera/*", "rt/zeus/gnss/*",
                      "rt/zeus/imu/*"}));
      break;
    case Role::kCommander:
      rules = fmt::format("<publish>{}{}</publish><subscribe>{}</subscribe>",
                          topics_xml({topics::kCommand, topics::kRequest, topics::kHeartbeat}),
                          partitions,
                          topics_xml({topics::kVehicleState, topics::kSupervisorStatus,
                                      topics::kReply, topics::kTfStatic, "rt/zeus/lidar/*",
                                      "rt/zeus/camera/*", "rt/zeus/gnss/*", "rt/zeus/imu/*"}));
      break;
    case Role::kObserver:
      rules = fmt::format("<subscribe>{}</subscribe>",
                          topics_xml({topics::kVehicleState, topics::kSupervisorStatus,
                                      topics::kReply, topics::kTfStatic, "rt/zeus/lidar/*",
                                      "rt/zeus/camera/*", "rt/zeus/gnss/*", "rt/zeus/imu/*"}));
      break;
  }
  return fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
      "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
      "omg_shared_ca_permissions.xsd\">\n"
      "  <permissions>\n"
      "    <grant name=\"{}_{}\">\n"
      "      <subject_name>{}</subject_name>\n"
      "      <validity><not_before>{}</not_before><not_after>{}</not_after></validity>\n"
      "      <allow_rule>{}{}</allow_rule>\n"
      "      <default>DENY</default>\n"
      "    </grant>\n"
      "  </permissions>\n"
      "</dds>\n",
      to_string(role), name, subject_of(name), iso_time(validity.not_before_s),
      iso_time(validity.not_after_s), kDomains, rules);
}

}  // namespace zeus::interface::keys
