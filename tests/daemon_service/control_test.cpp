// Requests and replies through the real Unix socket, and the socket's life cycle.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "proprio/daemon/config.hpp"
#include "proprio/daemon/control.hpp"
#include "proprio_test/temp_dir.hpp"

namespace proprio::daemon {
namespace {

using nlohmann::json;

// A small daemon stand-in: status and profile get/set, the way propriod registers them.
class ControlTest : public ::testing::Test {
 protected:
  void SetUp() override {
    server_.on("status", [](const json&) { return json{{"state", "running"}, {"rate_hz", 500}}; });
    server_.on("profile", [this](const json& request) {
      std::lock_guard lock(mutex_);
      const std::string action = request.value("action", "get");
      if (action == "set") {
        if (!request.contains("name") || !request["name"].is_string()) return control_error("profile set needs a name");
        profile_ = request["name"].get<std::string>();
      }
      return json{{"profile", profile_}};
    });
    server_.on("explode", [](const json&) -> json { throw std::runtime_error("boom"); });
    options_.socket_path = dir_.path() + "/control";
    std::string error;
    ASSERT_TRUE(server_.start(options_, error)) << error;
  }

  json call(const json& request) {
    std::string error;
    auto reply = control_call(options_.socket_path, request, 2000, error);
    EXPECT_TRUE(reply.has_value()) << error;
    return reply.value_or(json{});
  }

  test::TempDir dir_;
  ControlServerOptions options_;
  std::mutex mutex_;
  std::string profile_ = "default";
  // Last, so it is destroyed first: its destructor joins the server thread before the state
  // its handlers use goes away.
  ControlServer server_;
};

TEST_F(ControlTest, RoundTripThroughTheSocket) {
  const json status = call({{"cmd", "status"}});
  EXPECT_EQ(status["ok"], true);
  EXPECT_EQ(status["state"], "running");
  EXPECT_EQ(status["rate_hz"], 500);
}

TEST_F(ControlTest, HandlersChangeDaemonState) {
  EXPECT_EQ(call({{"cmd", "profile"}})["profile"], "default");
  const json set = call({{"cmd", "profile"}, {"action", "set"}, {"name", "alice"}});
  EXPECT_EQ(set["ok"], true);
  EXPECT_EQ(set["profile"], "alice");
  EXPECT_EQ(call({{"cmd", "profile"}, {"action", "get"}})["profile"], "alice");
  const json refused = call({{"cmd", "profile"}, {"action", "set"}});
  EXPECT_EQ(refused["ok"], false);
  EXPECT_EQ(refused["error"], "profile set needs a name");
}

TEST_F(ControlTest, UnknownCommandListsTheKnownOnes) {
  const json reply = call({{"cmd", "dance"}});
  EXPECT_EQ(reply["ok"], false);
  EXPECT_EQ(reply["error"], "unknown command 'dance'; this propriod knows: explode, profile, status");
}

TEST_F(ControlTest, HandlerExceptionBecomesAnErrorReply) {
  const json reply = call({{"cmd", "explode"}});
  EXPECT_EQ(reply["ok"], false);
  EXPECT_EQ(reply["error"], "command 'explode' failed: boom");
  EXPECT_EQ(call({{"cmd", "status"}})["ok"], true);  // the server survived
}

TEST_F(ControlTest, BadRequestsGetOneLineErrors) {
  EXPECT_EQ(server_.handle_line("not json")["error"],
            "request is not valid JSON; send one object per line, e.g. {\"cmd\":\"status\"}");
  EXPECT_EQ(server_.handle_line("[1,2]")["ok"], false);
  EXPECT_EQ(server_.handle_line("{\"cmd\": 5}")["ok"], false);
}

// Several requests on one connection, split across writes, answered in order.
TEST_F(ControlTest, PipelinedRawRequests) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strcpy(addr.sun_path, options_.socket_path.c_str());
  ASSERT_EQ(::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr), 0);
  const std::string part1 = "{\"cmd\":\"status\"}\ngarbage\n{\"cmd\":\"pro";
  const std::string part2 = "file\"}\n";
  ASSERT_EQ(::send(fd, part1.data(), part1.size(), 0), static_cast<ssize_t>(part1.size()));
  ASSERT_EQ(::send(fd, part2.data(), part2.size(), 0), static_cast<ssize_t>(part2.size()));
  std::string replies;
  while (std::count(replies.begin(), replies.end(), '\n') < 3) {
    char buffer[1024];
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    ASSERT_GT(n, 0);
    replies.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  std::vector<json> lines;
  std::size_t start = 0;
  for (std::size_t nl; (nl = replies.find('\n', start)) != std::string::npos; start = nl + 1) {
    lines.push_back(json::parse(replies.substr(start, nl - start)));
  }
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0]["state"], "running");
  EXPECT_EQ(lines[1]["ok"], false);
  EXPECT_EQ(lines[2]["profile"], "default");
}

TEST_F(ControlTest, SocketFileHasTheConfiguredModeAndIsRemovedOnStop) {
  struct stat st {};
  ASSERT_EQ(::stat(options_.socket_path.c_str(), &st), 0);
  EXPECT_TRUE(S_ISSOCK(st.st_mode));
  EXPECT_EQ(st.st_mode & 0777, 0660u);
  server_.stop();
  EXPECT_NE(::stat(options_.socket_path.c_str(), &st), 0);
  std::string error;
  EXPECT_FALSE(control_call(options_.socket_path, {{"cmd", "status"}}, 500, error));
  EXPECT_NE(error.find("cannot connect to propriod at " + options_.socket_path + ": No such file or directory"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("systemctl status propriod"), std::string::npos);
}

TEST_F(ControlTest, ASecondServerOnALiveSocketIsRefused) {
  ControlServer second;
  std::string error;
  EXPECT_FALSE(second.start(options_, error));
  EXPECT_NE(error.find("another propriod is already listening"), std::string::npos) << error;
  EXPECT_EQ(call({{"cmd", "status"}})["ok"], true);  // and the first one keeps its socket
}

TEST(ControlServerStart, StaleSocketOfACrashedDaemonIsReplaced) {
  test::TempDir dir;
  const std::string path = dir.path() + "/control";
  // A bound socket whose owner is gone, like after kill -9.
  const int stale = ::socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strcpy(addr.sun_path, path.c_str());
  ASSERT_EQ(::bind(stale, reinterpret_cast<const sockaddr*>(&addr), sizeof addr), 0);
  ::close(stale);
  ControlServer server;
  server.on("status", [](const json&) { return json{{"state", "running"}}; });
  ControlServerOptions options;
  options.socket_path = path;
  std::string error;
  ASSERT_TRUE(server.start(options, error)) << error;
  EXPECT_EQ(control_call(path, {{"cmd", "status"}}, 2000, error).value_or(json{})["state"], "running") << error;
}

TEST(ControlServerStart, PathThatIsNotASocketIsLeftAlone) {
  test::TempDir dir;
  const std::string path = dir.write("control", "precious");
  ControlServer server;
  ControlServerOptions options;
  options.socket_path = path;
  std::string error;
  EXPECT_FALSE(server.start(options, error));
  EXPECT_EQ(error, path + " exists and is not a socket; remove it or set [control] socket elsewhere");
}

TEST(ControlServerStart, TooLongPathIsAClearError) {
  ControlServer server;
  ControlServerOptions options;
  options.socket_path = "/tmp/" + std::string(200, 'x');
  std::string error;
  EXPECT_FALSE(server.start(options, error));
  EXPECT_NE(error.find("must be 1..107 bytes long"), std::string::npos) << error;
}

TEST(ControlOptions, EmptyGroupMeansTheDaemonsGroupAndUnknownGroupIsAnError) {
  ControlConfig config;
  config.socket = "/tmp/x/control";
  std::string error;
  const auto options = control_server_options(config, error);
  ASSERT_TRUE(options);
  EXPECT_EQ(options->group, ::getegid());
  EXPECT_EQ(options->socket_path, "/tmp/x/control");
  config.group = "no-such-group-proprio";
  EXPECT_FALSE(control_server_options(config, error));
  EXPECT_EQ(error.rfind("[control] group: group 'no-such-group-proprio' does not exist", 0), 0u) << error;
}

TEST(ControlSocketPath, FollowsSystemdAndTheSession) {
  ::setenv("RUNTIME_DIRECTORY", "/run/proprio-x", 1);
  EXPECT_EQ(default_control_socket_path(), "/run/proprio-x/control");
  ::unsetenv("RUNTIME_DIRECTORY");
  if (::geteuid() == 0) {
    EXPECT_EQ(default_control_socket_path(), "/run/proprio/control");
  }
  EXPECT_EQ(client_control_socket_path("/tmp/given"), "/tmp/given");
  ::setenv("PROPRIO_CONTROL_SOCKET", "/tmp/from-env", 1);
  EXPECT_EQ(client_control_socket_path(""), "/tmp/from-env");
  ::unsetenv("PROPRIO_CONTROL_SOCKET");
}

// A user service (not root, no RUNTIME_DIRECTORY) puts its socket in the session's runtime
// directory. As root the check runs in a child that first drops to nobody (65534).
TEST(ControlSocketPath, AUserServiceUsesTheSessionRuntimeDirectory) {
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    if (::geteuid() == 0 && (::setgid(65534) != 0 || ::setuid(65534) != 0)) ::_exit(3);
    if (::geteuid() == 0) ::_exit(4);
    ::unsetenv("RUNTIME_DIRECTORY");
    ::setenv("XDG_RUNTIME_DIR", "/run/user/4242", 1);
    ::_exit(default_control_socket_path() == "/run/user/4242/proprio/control" ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "1: wrong path, 3/4: could not drop root in the child";
}

}  // namespace
}  // namespace proprio::daemon
