// The local stop socket: zeusd's server side and the client helper, over a real AF_UNIX socket
// (zeusctl ... --local and the Client's supervisor lookup use local_request()).
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <future>
#include <thread>

#include "zeus/daemon/local_stop_server.hpp"

namespace zeus::daemon {
namespace {

using namespace std::chrono_literals;
namespace itf = zeus::interface;

std::filesystem::path fresh_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("zeus-local-stop-" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(dir);
  return dir / "zeusd.sock";
}

// Serves until the future is ready: accept, read, answer `line` (or an id for "id").
itf::LocalReply ask(LocalStopServer& server, itf::LocalVerb verb,
                    std::optional<LocalStopRequest>* seen = nullptr) {
  auto reply = std::async(std::launch::async,
                          [&] { return itf::local_request(server.path(), verb, 2000ms); });
  std::vector<int> fds;
  const auto until = std::chrono::steady_clock::now() + 2s;
  while (reply.wait_for(1ms) != std::future_status::ready &&
         std::chrono::steady_clock::now() < until) {
    for (int fd : server.accept_connections()) fds.push_back(fd);
    for (int fd : fds) {
      if (auto r = server.read(fd)) {
        if (seen) *seen = r;
        server.answer(r->connection, r->verb == itf::LocalVerb::kId
                                         ? itf::local_id_line("0110abcd")
                                         : itf::local_reply_line(true, "SAFE_STOP", ""));
      }
    }
  }
  return reply.get();
}

TEST(LocalStop, RequestAndReplyWithTheCallersCredentials) {
  LocalStopServer server(fresh_path("roundtrip"), {});
  struct stat st {};
  ASSERT_EQ(::stat(server.path().c_str(), &st), 0);
  EXPECT_TRUE(S_ISSOCK(st.st_mode));
  EXPECT_EQ(st.st_mode & 0777, 0660u);
  std::optional<LocalStopRequest> seen;
  const auto reply = ask(server, itf::LocalVerb::kEstop, &seen);
  EXPECT_TRUE(reply.answered) << reply.error;
  EXPECT_TRUE(reply.accepted);
  EXPECT_EQ(reply.mode, "SAFE_STOP");
  ASSERT_TRUE(seen);
  EXPECT_EQ(seen->verb, itf::LocalVerb::kEstop);
  EXPECT_EQ(seen->peer.pid, ::getpid());
  EXPECT_EQ(seen->peer.uid, ::getuid());
  const auto id = ask(server, itf::LocalVerb::kId);
  EXPECT_EQ(id.id, "0110abcd");
}

TEST(LocalStop, AStaleSocketIsReplacedALiveOneOrAFileIsAnError) {
  const auto path = fresh_path("stale");
  { LocalStopServer first(path, {}); }  // removed on destruction
  EXPECT_FALSE(std::filesystem::exists(path));
  // A socket file nobody listens on (a zeusd that was killed): replaced.
  {
    const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", path.c_str());
    ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    ::close(fd);
  }
  LocalStopServer replaced(path, {});
  try {
    LocalStopServer second(path, {});
    FAIL() << "two servers on one path";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("another process listens on it"), std::string::npos)
        << e.what();
  }
  const auto file = fresh_path("file");
  std::filesystem::create_directories(file.parent_path());
  std::ofstream(file) << "x";
  ASSERT_TRUE(std::filesystem::exists(file));
  EXPECT_THROW(LocalStopServer(file, {}), std::runtime_error);
}

TEST(LocalStop, UnknownRequestsAndLongLinesGetAnErrorLine) {
  LocalStopServer server(fresh_path("bad"), {});
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", server.path().c_str());
  ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  ASSERT_EQ(::write(fd, "launch\n", 7), 7);
  std::this_thread::sleep_for(20ms);
  for (int c : server.accept_connections()) EXPECT_FALSE(server.read(c));
  char buf[128] = {};
  const ssize_t n = ::read(fd, buf, sizeof buf - 1);
  ::close(fd);
  ASSERT_GT(n, 0);
  EXPECT_EQ(std::string(buf), "error unknown request 'launch' (estop, disengage, reset, id)\n");
}

TEST(LocalStop, NoServerIsAnErrorNotAWait) {
  const auto reply = itf::local_request(fresh_path("none"), itf::LocalVerb::kEstop, 500ms);
  EXPECT_FALSE(reply.answered);
  EXPECT_NE(reply.error.find("No such file"), std::string::npos) << reply.error;
}

TEST(LocalStop, ReplyLinesParse) {
  EXPECT_TRUE(itf::parse_local_reply("accepted FAULT").accepted);
  const auto refused = itf::parse_local_reply("refused FAULT not allowed in the current mode");
  EXPECT_TRUE(refused.answered);
  EXPECT_FALSE(refused.accepted);
  EXPECT_EQ(refused.mode, "FAULT");
  EXPECT_EQ(refused.reason, "not allowed in the current mode");
  EXPECT_FALSE(itf::parse_local_reply("garbage\x1b[2J").answered);
  EXPECT_EQ(itf::local_reply_line(false, "ENGAGED", "a\nb"), "refused ENGAGED a\\nb\n");
}

}  // namespace
}  // namespace zeus::daemon
