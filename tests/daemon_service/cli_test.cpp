// The built `proprio` binary against a real control socket: what a person sees, which exit code.
#include <gtest/gtest.h>

#include <filesystem>
#include <mutex>

#include "proprio/daemon/control.hpp"
#include "proprio_test/process.hpp"
#include "proprio_test/temp_dir.hpp"

namespace proprio::daemon {
namespace {

using nlohmann::json;

const std::string kProprio = std::string(PROPRIO_BIN_DIR) + "/proprio";

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(kProprio)) {
      GTEST_SKIP() << "the proprio CLI is not built (" << kProprio << "): CLI NOT tested; build target 'proprio'";
    }
    server_.on("status", [](const json&) { return json{{"state", "running"}, {"rate_hz", 500}}; });
    server_.on("recenter", [this](const json&) {
      std::lock_guard lock(mutex_);
      ++recenters_;
      return json{};
    });
    server_.on("calibrate", [this](const json& r) {
      std::lock_guard lock(mutex_);
      last_ = r;
      return r.value("kind", "") == "gyro" ? json{{"devices", 3}} : control_error("stand in a T-pose first");
    });
    server_.on("profile", [this](const json& r) {
      std::lock_guard lock(mutex_);
      last_ = r;
      return json{{"profile", r.value("name", std::string("default"))}};
    });
    options_.socket_path = dir_.path() + "/control";
    std::string error;
    ASSERT_TRUE(server_.start(options_, error)) << error;
  }
  int proprio(const std::string& args, std::string& out) {
    return test::run_command(kProprio + " " + args + " --socket '" + options_.socket_path + "'", out);
  }
  test::TempDir dir_;
  ControlServerOptions options_;
  std::mutex mutex_;
  int recenters_ = 0;
  json last_;
  // Last, so it is destroyed first: its destructor joins the server thread before the state
  // its handlers write goes away (TSan saw last_ destroyed while the thread could still run).
  ControlServer server_;
};

TEST_F(CliTest, StatusPrintsTheReply) {
  std::string out;
  EXPECT_EQ(proprio("status", out), 0) << out;
  EXPECT_NE(out.find("state: running\n"), std::string::npos) << out;
  EXPECT_NE(out.find("rate_hz: 500\n"), std::string::npos) << out;
  EXPECT_EQ(proprio("status --json", out), 0);
  EXPECT_EQ(json::parse(out)["state"], "running");
}

TEST_F(CliTest, RecenterReachesTheDaemon) {
  std::string out;
  EXPECT_EQ(proprio("recenter", out), 0) << out;
  std::lock_guard lock(mutex_);
  EXPECT_EQ(recenters_, 1);
}

TEST_F(CliTest, CalibrateSendsKindAndDeviceAndReportsRefusal) {
  std::string out;
  EXPECT_EQ(proprio("calibrate gyro --device serial:LHR-1", out), 0) << out;
  {
    std::lock_guard lock(mutex_);
    EXPECT_EQ(last_["kind"], "gyro");
    EXPECT_EQ(last_["device"], "serial:LHR-1");
  }
  EXPECT_EQ(proprio("calibrate", out), 1) << out;  // tpose by default, refused by this stand-in
  EXPECT_NE(out.find("proprio: propriod refused 'calibrate': stand in a T-pose first"), std::string::npos) << out;
  EXPECT_EQ(proprio("calibrate sideways", out), 2) << out;  // not a kind: a usage error
}

TEST_F(CliTest, ProfileSetSendsTheName) {
  std::string out;
  EXPECT_EQ(proprio("profile set alice", out), 0) << out;
  EXPECT_NE(out.find("profile: alice"), std::string::npos) << out;
  std::lock_guard lock(mutex_);
  EXPECT_EQ(last_["action"], "set");
  EXPECT_EQ(last_["name"], "alice");
}

TEST_F(CliTest, NoDaemonIsExitThreeWithAHint) {
  server_.stop();
  std::string out;
  EXPECT_EQ(proprio("status", out), 3);
  EXPECT_NE(out.find("is propriod running?"), std::string::npos) << out;
}

}  // namespace
}  // namespace proprio::daemon
