// The bench's claim on ports and DDS domains, against real sockets and a real participant.
#include "zeus/bench/resources.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include "zeus/interface/dds_config.hpp"
#include "zeus/testing/dds_domain.hpp"

namespace zeus::bench {
namespace {

TEST(BenchResources, AFreePortIsFreeAndATakenOneIsSeen) {
  const auto port = free_port(Proto::kUdp);
  EXPECT_FALSE(port_taken(Proto::kUdp, port));
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  sa.sin_port = htons(port);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&sa), sizeof sa), 0);
  EXPECT_TRUE(port_taken(Proto::kUdp, port));
  ::close(fd);
}

TEST(BenchResources, ADomainWithAParticipantIsInUse) {
  const testing::DdsDomainLease domain;
  EXPECT_FALSE(domain_in_use(domain.id()).has_value());
  const auto participant = interface::create_participant({domain.id(), {}, {}});
  const auto busy = domain_in_use(domain.id());
  ASSERT_TRUE(busy.has_value());
  EXPECT_NE(busy->find("is bound"), std::string::npos) << *busy;
  try {
    DomainLease lease(domain.id());
    ADD_FAILURE() << "took a domain another participant is on";
  } catch (const ResourceError& e) {
    EXPECT_NE(std::string(e.what()).find("is in use on this host"), std::string::npos) << e.what();
  }
  dds_delete(participant);
}

TEST(BenchResources, ADomainLeaseIsExclusive) {
  const testing::DdsDomainLease domain;
  DomainLease first(domain.id());
  EXPECT_EQ(first.id(), domain.id());
  try {
    DomainLease second(domain.id());
    ADD_FAILURE() << "two leases of one domain";
  } catch (const ResourceError& e) {
    EXPECT_NE(std::string(e.what()).find("another bench holds"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace zeus::bench
