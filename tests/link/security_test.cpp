// DDS Security on the link, with real certificates made at test time (zeus/interface/keys.hpp)
// and real participants on loopback: the daemon side is a link_peer process, the clients are
// link_peer processes or a Client in this process.
#include "zeus/interface/security.hpp"

#include <gtest/gtest.h>
#include <pcap/pcap.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "process.hpp"
#include "zeus/client/client.hpp"
#include "zeus/interface/endpoint.hpp"
#include "zeus/interface/keys.hpp"
#include "zeus/interface/topics.hpp"

namespace zeus::link::test {
namespace {

namespace fs = std::filesystem;
namespace keys = interface::keys;
namespace files = interface::identity_files;
using namespace std::chrono_literals;

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::trunc) << text;
}

// Two independent key sets: the car's and a stranger's.
class Security : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("zeus-security-" + std::to_string(::getpid()) + "-" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    keys::init(car_keys());
    keys::init(other_keys());
  }
  void TearDown() override { fs::remove_all(root_); }

  fs::path car_keys() const { return root_ / "car"; }
  fs::path other_keys() const { return root_ / "other"; }
  fs::path issue(const fs::path& ca, const std::string& name, keys::Role role,
                 keys::Protection sensors = keys::Protection::kSign) {
    keys::IssueOptions options;
    options.role = role;
    options.sensors = sensors;
    return keys::issue(ca, name, options);
  }

  std::unique_ptr<ChildProcess> start_daemon(const fs::path& identity, bool sensors = false) {
    std::vector<std::string> argv = {tests_bin("link_peer"), "daemon"};
    if (sensors) argv.push_back("--sensors");
    if (!identity.empty()) argv.insert(argv.end(), {"--identity", identity.string()});
    auto daemon = std::make_unique<ChildProcess>(argv, std::vector<std::string>{domain_env()});
    EXPECT_TRUE(daemon->wait_for_line("READY", 10s)) << daemon->history_text();
    return daemon;
  }
  RunResult drive(const fs::path& identity, const std::string& name = "drive",
                  std::chrono::milliseconds run_for = 15s) {
    std::vector<std::string> argv = {tests_bin("link_peer"), "drive", "--name", name,
                                     "--commands",           "20"};
    if (!identity.empty()) argv.insert(argv.end(), {"--identity", identity.string()});
    return run(argv, {domain_env()}, run_for);
  }

  // A refused client: it never engages, the daemon sees none of its requests or commands, and
  // one side (whichever Cyclone made the handshake's replier) names `cause`.
  void expect_refused(const fs::path& client_identity, const std::string& cause) {
    const auto daemon = start_daemon(zeusd_identity());
    const RunResult client = drive(client_identity);
    EXPECT_EQ(client.output.find("ENGAGED"), std::string::npos) << client.output;
    EXPECT_NE(client.output.find("NO_DAEMON"), std::string::npos) << client.output;
    daemon->wait_for_line("SECURITY", 1s);
    const std::string daemon_side = daemon->history_text();
    EXPECT_EQ(daemon_side.find("REQUEST"), std::string::npos) << daemon_side;
    EXPECT_EQ(daemon_side.find("COMMAND"), std::string::npos) << daemon_side;
    EXPECT_TRUE(daemon_side.find(cause) != std::string::npos ||
                client.output.find(cause) != std::string::npos)
        << "neither side named '" << cause << "'\ndaemon:\n"
        << daemon_side << "\nclient:\n"
        << client.output;
  }

  fs::path zeusd_identity() {
    if (zeusd_.empty()) zeusd_ = issue(car_keys(), "zeusd", keys::Role::kZeusd);
    return zeusd_;
  }

  fs::path root_;
  fs::path zeusd_;
};

std::string refusal_of(const fs::path& identity) {
  try {
    interface::check_identity(identity);
  } catch (const interface::SecurityError& e) {
    return e.what();
  }
  return {};
}

TEST_F(Security, EachRoleGetsItsPermissionsAndAChecksOutIdentity) {
  for (const auto& [name, role] :
       {std::pair{"zd", keys::Role::kZeusd}, std::pair{"alice", keys::Role::kCommander},
        std::pair{"watcher", keys::Role::kObserver}}) {
    const fs::path dir = issue(car_keys(), name, role);
    const auto info = interface::check_identity(dir);
    EXPECT_EQ(info.name, name);
    EXPECT_EQ(info.subject, keys::subject_of(name));
    const std::string permissions = read_text(dir / "permissions.xml");
    const bool publishes_commands =
        permissions.find("<publish><topics><topic>rt/zeus/command") != std::string::npos;
    EXPECT_EQ(publishes_commands, role == keys::Role::kCommander) << permissions;
    EXPECT_EQ(permissions.find("<publish>") != std::string::npos, role != keys::Role::kObserver);
    // rt/tf_static: zeusd publishes the sensors' mounting, every other role reads it.
    const auto tf_static = permissions.find("<topic>rt/tf_static</topic>");
    ASSERT_NE(tf_static, std::string::npos) << permissions;
    EXPECT_EQ(tf_static < permissions.find("<subscribe>"), role == keys::Role::kZeusd)
        << permissions;
    EXPECT_NE(read_text(dir / files::kPermissions).find("application/x-pkcs7-signature"),
              std::string::npos);
  }
  EXPECT_THROW(keys::init(car_keys()), keys::KeyError);  // never replaces a CA
  EXPECT_THROW(issue(car_keys(), "Bad Name", keys::Role::kObserver), keys::KeyError);
}

TEST_F(Security, ExpiredCertificateIsRefusedNamingTheDate) {
  keys::IssueOptions options;
  options.role = keys::Role::kCommander;
  options.validity = {1'600'000'000, 1'600'086'400};  // a day in September 2020
  const fs::path dir = keys::issue(car_keys(), "old", options);
  const std::string why = refusal_of(dir);
  EXPECT_NE(why.find("the certificate of 'old' expired on 2020-09-14"), std::string::npos) << why;
  // And a client given it says so instead of joining.
  client::ClientConfig config;
  config.dds.domain_id = test_domain();
  config.dds.identity = dir.string();
  try {
    client::Client car(config);
    FAIL() << "a client with an expired certificate started";
  } catch (const interface::SecurityError& e) {
    EXPECT_NE(std::string(e.what()).find("expired"), std::string::npos) << e.what();
  }
}

TEST_F(Security, SubjectMissingFromThePermissionsIsRefused) {
  const fs::path dir = issue(car_keys(), "carol", keys::Role::kCommander);
  // Permissions properly signed by the car's permissions CA, but granting someone else.
  const std::string xml =
      keys::permissions_xml("dave", keys::Role::kCommander, keys::validity_for_days(1));
  write_text(dir / files::kPermissions, keys::sign_smime(xml, car_keys() / "permissions_ca.pem",
                                                         car_keys() / "permissions_ca_key.pem"));
  const std::string why = refusal_of(dir);
  EXPECT_NE(why.find("the subject CN=carol,O=zeus is not in the permissions (they grant: "
                     "CN=dave,O=zeus)"),
            std::string::npos)
      << why;
  const RunResult client = drive(dir);
  EXPECT_NE(client.output.find("is not in the permissions"), std::string::npos) << client.output;
}

TEST_F(Security, PermissionsSignedByAnotherCaAreRefused) {
  // Locally: the identity's own permissions CA does not verify them.
  const fs::path local = issue(car_keys(), "erin", keys::Role::kCommander);
  write_text(
      local / files::kPermissions,
      keys::sign_smime(read_text(local / "permissions.xml"), other_keys() / "permissions_ca.pem",
                       other_keys() / "permissions_ca_key.pem"));
  EXPECT_NE(refusal_of(local).find("the permissions is not signed by the permissions CA"),
            std::string::npos)
      << refusal_of(local);
  // Remotely: a client that trusts the other permissions CA (consistent in itself) is refused
  // by the car's zeusd.
  const fs::path remote = issue(car_keys(), "frank", keys::Role::kCommander);
  fs::copy_file(other_keys() / "permissions_ca.pem", remote / files::kPermissionsCa,
                fs::copy_options::overwrite_existing);
  fs::copy_file(other_keys() / "governance-sign.p7s", remote / files::kGovernance,
                fs::copy_options::overwrite_existing);
  write_text(
      remote / files::kPermissions,
      keys::sign_smime(read_text(remote / "permissions.xml"), other_keys() / "permissions_ca.pem",
                       other_keys() / "permissions_ca_key.pem"));
  ASSERT_EQ(refusal_of(remote), "");
  expect_refused(remote, "its permissions are not signed by this participant's permissions CA");
}

TEST_F(Security, CertificateOfAnotherCaIsRefused) {
  expect_refused(issue(other_keys(), "mallory", keys::Role::kCommander),
                 "its certificate is not signed by this participant's identity CA");
}

TEST_F(Security, GovernanceMismatchIsRefused) {
  const fs::path dir = issue(car_keys(), "grace", keys::Role::kCommander);
  std::string xml = read_text(car_keys() / "governance-sign.xml");
  const std::string from = "<discovery_protection_kind>ENCRYPT";
  xml.replace(xml.find(from), from.size(), "<discovery_protection_kind>SIGN");
  write_text(dir / files::kGovernance, keys::sign_smime(xml, car_keys() / "permissions_ca.pem",
                                                        car_keys() / "permissions_ca_key.pem"));
  ASSERT_EQ(refusal_of(dir), "");
  expect_refused(dir, "its governance differs from this participant's");
}

// A sensor-only participant (an observer: it only reads) whose governance differs from the
// car's is refused as a commander would be: it sees no status and no sensor sample, while an
// observer of the same car with the car's governance receives the stream. Each observer is a
// process of its own: Cyclone's security plugins are per domain in a process.
TEST_F(Security, SensorOnlyParticipantWithAnotherGovernanceReadsNothing) {
  const fs::path matching = issue(car_keys(), "otto", keys::Role::kObserver);
  const fs::path mismatched = issue(car_keys(), "oscar", keys::Role::kObserver);
  std::string xml = read_text(car_keys() / "governance-sign.xml");
  const std::string from = "<discovery_protection_kind>ENCRYPT";
  xml.replace(xml.find(from), from.size(), "<discovery_protection_kind>SIGN");
  write_text(mismatched / files::kGovernance,
             keys::sign_smime(xml, car_keys() / "permissions_ca.pem",
                              car_keys() / "permissions_ca_key.pem"));
  ASSERT_EQ(refusal_of(mismatched), "");
  const auto daemon = start_daemon(zeusd_identity(), /*sensors=*/true);
  const auto observe = [&](const fs::path& identity) {
    return run(
        {tests_bin("link_peer"), "observe", "--seconds", "6", "--identity", identity.string()},
        {domain_env()}, 20s);
  };
  const auto fixes = [](const RunResult& r) {
    const auto at = r.output.find("FIXES ");
    return at == std::string::npos ? -1 : std::stoi(r.output.substr(at + 6));
  };

  const RunResult reader = observe(matching);
  EXPECT_EQ(reader.output.find("NO_DAEMON"), std::string::npos) << reader.output;
  EXPECT_GE(fixes(reader), 5) << "the car's own observer got no GNSS fix:\n" << reader.output;

  const RunResult stranger = observe(mismatched);
  EXPECT_NE(stranger.output.find("NO_DAEMON"), std::string::npos) << stranger.output;
  EXPECT_EQ(fixes(stranger), 0) << "a participant of another governance read a sensor:\n"
                                << stranger.output;
  daemon->wait_for_line("SECURITY", 1s);
  const std::string cause = "its governance differs from this participant's";
  EXPECT_TRUE(stranger.output.find(cause) != std::string::npos ||
              daemon->history_text().find(cause) != std::string::npos)
      << "neither side named the governance mismatch\nobserver:\n"
      << stranger.output << "\ndaemon:\n"
      << daemon->history_text();
}

TEST_F(Security, RevokedIdentityIsRefused) {
  const fs::path dir = issue(car_keys(), "ivan", keys::Role::kCommander);
  zeusd_identity();
  keys::revoke(car_keys(), "ivan");
  EXPECT_NE(refusal_of(dir).find("the certificate of 'ivan' is revoked"), std::string::npos)
      << refusal_of(dir);
  // Without the CRL in its own directory it passes its own check, and the car's zeusd (new
  // CRL) refuses it.
  fs::remove(dir / files::kCrl);
  ASSERT_EQ(refusal_of(dir), "");
  expect_refused(dir, "its certificate is revoked");
}

TEST_F(Security, ParticipantWithoutCertificatesSeesNothingAndCommandsNothing) {
  const auto daemon = start_daemon(zeusd_identity());
  client::ClientConfig config;
  config.name = "nocert";
  config.dds.domain_id = test_domain();
  config.reply_timeout = 1s;
  config.supervisor_socket = "";
  client::Client car(config);
  EXPECT_FALSE(car.wait_for_daemon(3s));
  EXPECT_FALSE(car.status().has_value());
  EXPECT_FALSE(car.vehicle_state().has_value());
  EXPECT_FALSE(car.arm().accepted);
  for (int i = 0; i < 20; ++i) {
    client::Command c;
    c.accel_mps2 = 1.0;
    car.send(c);
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_FALSE(daemon->wait_for_line("REQUEST", 500ms));
  EXPECT_EQ(daemon->history_text().find("COMMAND"), std::string::npos) << daemon->history_text();
}

TEST_F(Security, ObserverReadsButCannotCreateACommandWriter) {
  const fs::path dir = issue(car_keys(), "olive", keys::Role::kObserver);
  const auto daemon = start_daemon(zeusd_identity());
  client::ClientConfig config;
  config.name = "observer";
  config.dds.domain_id = test_domain();
  config.dds.identity = dir.string();
  config.supervisor_socket = "";
  client::Client car(config);
  EXPECT_FALSE(car.can_command());
  EXPECT_NE(car.command_refusal().find("identity 'olive' may not command"), std::string::npos);
  EXPECT_TRUE(car.wait_for_daemon(10s)) << car.security_diagnosis();
  EXPECT_TRUE(car.status().has_value());
  const auto reply = car.arm();
  EXPECT_FALSE(reply.accepted);
  EXPECT_EQ(reply.reason, car.command_refusal());
  // Raw DDS refuses it too: the access-control plugin grants an observer no command topic,
  // so neither the topic nor a writer on it can be made.
  const auto* descriptor = interface::TypeSupport<interface::Command>::descriptor();
  const dds_entity_t topic = dds_create_topic(car.participant(), descriptor,
                                              interface::topics::kCommand, nullptr, nullptr);
  EXPECT_EQ(topic, DDS_RETCODE_NOT_ALLOWED_BY_SECURITY);
  if (topic > 0) {
    interface::QosPtr qos(dds_create_qos());
    dds_qset_partition1(qos.get(), keys::partition_of("olive").c_str());
    EXPECT_EQ(dds_create_writer(car.participant(), topic, qos.get(), nullptr),
              DDS_RETCODE_NOT_ALLOWED_BY_SECURITY);
  }
  EXPECT_FALSE(daemon->wait_for_line("REQUEST", 300ms));
}

TEST_F(Security, CommanderIsNamedByItsAuthenticatedIdentity) {
  const fs::path dir = issue(car_keys(), "alice", keys::Role::kCommander);
  const auto daemon = start_daemon(zeusd_identity());
  const RunResult client = drive(dir, "claims-to-be-bob", 6s);
  EXPECT_NE(client.output.find("COMMANDS_DONE"), std::string::npos) << client.output;
  const auto lease = daemon->wait_for_line("EVENT lease acquired", 1s);
  ASSERT_TRUE(lease) << daemon->history_text();
  EXPECT_NE(lease->find("identity 'alice' (calls itself 'claims-to-be-bob')"), std::string::npos)
      << *lease;
  EXPECT_TRUE(daemon->wait_for_line("COMMAND 20 ", 1s)) << daemon->history_text();
}

// Every UDP payload on lo while `session` runs.
std::string capture_loopback(const std::function<void()>& session, std::string& error) {
  char errbuf[PCAP_ERRBUF_SIZE] = {};
  pcap_t* pcap = pcap_open_live("lo", 65535, 0, 50, errbuf);
  if (pcap == nullptr) {
    error = errbuf;
    return {};
  }
  bpf_program filter{};
  if (pcap_compile(pcap, &filter, "udp", 1, PCAP_NETMASK_UNKNOWN) != 0 ||
      pcap_setfilter(pcap, &filter) != 0) {
    error = pcap_geterr(pcap);
    pcap_close(pcap);
    return {};
  }
  pcap_freecode(&filter);
  // Non-blocking: on Linux a blocking read's timeout only runs once a packet came.
  if (pcap_setnonblock(pcap, 1, errbuf) != 0) {
    error = errbuf;
    pcap_close(pcap);
    return {};
  }
  std::string bytes;
  std::atomic<bool> done{false};
  std::thread reader([&] {
    while (!done) {
      std::this_thread::sleep_for(2ms);
      pcap_dispatch(
          pcap, -1,
          [](u_char* user, const pcap_pkthdr* header, const u_char* data) {
            reinterpret_cast<std::string*>(user)->append(reinterpret_cast<const char*>(data),
                                                         header->caplen);
          },
          reinterpret_cast<u_char*>(&bytes));
    }
  });
  session();
  std::this_thread::sleep_for(200ms);
  done = true;  // the reader drains what the kernel holds on its last round
  reader.join();
  pcap_close(pcap);
  return bytes;
}

TEST_F(Security, NoCommandPayloadInClearOnTheWire) {
  const std::string marker = "cleartextmarker";
  const fs::path commander = issue(car_keys(), "alice", keys::Role::kCommander);
  std::string error;
  // Control run, unsecured: the capture sees the commander name the commands carry.
  std::string plain;
  const std::string clear = capture_loopback(
      [&] {
        const auto daemon = start_daemon({});
        plain = drive({}, marker, 6s).output;
      },
      error);
  if (!error.empty()) GTEST_SKIP() << "cannot capture on lo (needs CAP_NET_RAW): " << error;
  ASSERT_NE(plain.find("COMMANDS_DONE"), std::string::npos) << plain;
  ASSERT_NE(clear.find(marker), std::string::npos) << "the control capture missed the commands";
  std::string secured_output;
  const std::string secured = capture_loopback(
      [&] {
        const auto daemon = start_daemon(zeusd_identity());
        secured_output = drive(commander, marker, 6s).output;
        EXPECT_TRUE(daemon->wait_for_line("COMMAND 20 ", 1s)) << daemon->history_text();
      },
      error);
  ASSERT_NE(secured_output.find("COMMANDS_DONE"), std::string::npos) << secured_output;
  EXPECT_GT(secured.size(), 10'000u);
  EXPECT_EQ(secured.find(marker), std::string::npos) << "a command payload crossed lo in clear";
}

}  // namespace
}  // namespace zeus::link::test
