// SO_PEERCRED end to end: a forked child that becomes another user connects to the real socket.
#include <grp.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>

#include "proprio/daemon/control.hpp"
#include "proprio_test/temp_dir.hpp"

namespace proprio::daemon {
namespace {

using nlohmann::json;

constexpr uid_t kOtherUid = 54321;
constexpr gid_t kOtherGid = 54321;
constexpr gid_t kServiceGid = 54322;  // stands for the "proprio" group

struct ChildResult {
  bool exited = false;
  std::string reply;  // the reply line, or "ERROR: <why>"
};

// Runs control_call as (uid, gid, groups) in a child; the socket's file mode lets everyone
// connect, so only the SO_PEERCRED check decides.
ChildResult call_as(uid_t uid, gid_t gid, std::span<const gid_t> groups, const std::string& socket) {
  int fds[2];
  if (::pipe(fds) != 0) return {};
  const pid_t child = ::fork();
  if (child < 0) return {};
  if (child == 0) {
    ::close(fds[0]);
    if (::setgroups(groups.size(), groups.data()) != 0 || ::setgid(gid) != 0 || ::setuid(uid) != 0) ::_exit(99);
    std::string error;
    const auto reply = control_call(socket, {{"cmd", "status"}}, 2000, error);
    const std::string text = reply ? reply->dump() : "ERROR: " + error;
    [[maybe_unused]] const ssize_t n = ::write(fds[1], text.data(), text.size());
    ::_exit(0);
  }
  ::close(fds[1]);
  ChildResult result;
  char buffer[1024];
  ssize_t n;
  while ((n = ::read(fds[0], buffer, sizeof buffer)) > 0) result.reply.append(buffer, static_cast<std::size_t>(n));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(child, &status, 0);
  result.exited = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  return result;
}

class ControlPeerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (::geteuid() != 0) GTEST_SKIP() << "needs root to fork children of other uids; run the suite as root (CI does)";
    ASSERT_EQ(::chmod(dir_.path().c_str(), 0755), 0);
    server_.on("status", [](const json&) { return json{{"state", "running"}}; });
    ControlServerOptions options;
    options.socket_path = dir_.path() + "/control";
    options.mode = 0666;
    options.group = kServiceGid;
    std::string error;
    ASSERT_TRUE(server_.start(options, error)) << error;
  }
  test::TempDir dir_;
  ControlServer server_;
};

TEST_F(ControlPeerTest, AnotherUserIsRefusedWithAReason) {
  const std::array<gid_t, 1> groups = {kOtherGid};
  const ChildResult r = call_as(kOtherUid, kOtherGid, groups, server_.socket_path());
  ASSERT_TRUE(r.exited) << r.reply;
  const json reply = json::parse(r.reply, nullptr, false);
  ASSERT_TRUE(reply.is_object()) << r.reply;
  EXPECT_EQ(reply["ok"], false);
  const std::string why = reply.value("error", "");
  EXPECT_EQ(why.rfind("permission denied: uid 54321 is not root, not propriod's user (uid 0)", 0), 0u) << why;
  EXPECT_NE(why.find("gid 54322"), std::string::npos) << why;
  EXPECT_EQ(server_.refused_peers(), 1u);
}

TEST_F(ControlPeerTest, AMemberOfTheServiceGroupIsServed) {
  const std::array<gid_t, 2> groups = {kOtherGid, kServiceGid};
  const ChildResult r = call_as(kOtherUid, kOtherGid, groups, server_.socket_path());
  ASSERT_TRUE(r.exited) << r.reply;
  const json reply = json::parse(r.reply, nullptr, false);
  ASSERT_TRUE(reply.is_object()) << r.reply;
  EXPECT_EQ(reply["ok"], true);
  EXPECT_EQ(reply["state"], "running");
  EXPECT_EQ(server_.refused_peers(), 0u);
}

TEST_F(ControlPeerTest, RootIsServed) {
  std::string error;
  const auto reply = control_call(server_.socket_path(), {{"cmd", "status"}}, 2000, error);
  ASSERT_TRUE(reply) << error;
  EXPECT_EQ((*reply)["ok"], true);
}

}  // namespace
}  // namespace proprio::daemon
