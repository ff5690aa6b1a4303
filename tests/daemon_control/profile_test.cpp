// Calibration profiles over the control socket: save, list, set, errors, and the active
// profile surviving a restart of propriod.
#include <gtest/gtest.h>

#include "daemon_process.hpp"

namespace proprio::test {
namespace {

using nlohmann::json;

json call_ok(const Daemon& d, const json& request) {
  auto reply = d.call(request);
  EXPECT_TRUE(reply.has_value()) << request.dump();
  return reply.value_or(json{{"ok", false}, {"error", "no reply"}});
}

TEST(ControlProfiles, SaveSetListAndTheActiveProfileSurvivesARestart) {
  Daemon d;
  const std::string state = d.dir() + "/state";
  ASSERT_TRUE(d.start({"--fake=idle", "--state-dir", state})) << d.log();
  std::string out;
  ASSERT_EQ(d.proprio("calibrate tpose --height 1.62 --arm-span 1.40", out), 0) << out;
  ASSERT_EQ(d.proprio("profile save alice", out), 0) << out;
  EXPECT_NE(out.find("saved: " + state + "/profiles/alice.toml"), std::string::npos) << out;
  const std::string toml = read_file(state + "/profiles/alice.toml");
  EXPECT_NE(toml.find("manual_height_m = 1.6200"), std::string::npos) << toml;
  ASSERT_EQ(d.proprio("calibrate tpose --height 1.95 --arm-span 1.70", out), 0) << out;
  ASSERT_EQ(d.proprio("profile save tall", out), 0) << out;
  ASSERT_EQ(d.proprio("profile set alice --json", out), 0) << out;
  json set = json::parse(out);
  EXPECT_EQ(set["profile"], "alice");
  EXPECT_NEAR(set["height_m"].get<double>(), 1.62, 1e-4);
  EXPECT_NE(d.log().find("propriod: profile 'alice' applied (height 1.62 m"), std::string::npos) << d.log();

  const json list = call_ok(d, {{"cmd", "profile"}, {"action", "list"}});
  EXPECT_EQ(list["profiles"], json::array({"alice", "tall"})) << list.dump();
  EXPECT_EQ(list["active"], "alice");
  EXPECT_EQ(d.stop(), 0);

  // A new propriod on the same state directory comes back with alice's body.
  ASSERT_TRUE(d.start({"--fake=idle", "--state-dir", state})) << d.log();
  EXPECT_NE(d.log().find("propriod: applying profile 'alice' from " + state + "/profiles/alice.toml (height 1.62 m"),
            std::string::npos) << d.log();
  const json get = call_ok(d, {{"cmd", "profile"}, {"action", "get"}});
  EXPECT_EQ(get["profile"], "alice") << get.dump();
  EXPECT_NEAR(get["height_m"].get<double>(), 1.62, 1e-4) << get.dump();
  EXPECT_EQ(d.stop(), 0);
}

TEST(ControlProfiles, BadRequestsGetOneLineAndChangeNothing) {
  Daemon d;
  const std::string state = d.dir() + "/state";
  ASSERT_TRUE(d.start({"--fake=idle", "--state-dir", state})) << d.log();
  EXPECT_EQ(call_ok(d, {{"cmd", "profile"}, {"action", "set"}, {"name", "../etc/passwd"}})["error"],
            "profile name '../etc/passwd' must be 1-64 letters, digits, '_' or '-' (e.g. alice)");
  EXPECT_EQ(call_ok(d, {{"cmd", "profile"}, {"action", "set"}, {"name", "bob"}})["error"],
            "no profile 'bob' in " + state + "/profiles (save one with: proprio profile save bob)");
  EXPECT_EQ(call_ok(d, {{"cmd", "profile"}, {"action", "save"}})["error"], "profile save needs a name");
  EXPECT_EQ(call_ok(d, {{"cmd", "profile"}, {"action", "rename"}})["error"],
            "profile action 'rename' is not one of: get, list, set NAME, save NAME");
  // A hand-edited file with a typo is refused with its line, and the body stays as it was.
  ASSERT_EQ(call_ok(d, {{"cmd", "profile"}, {"action", "save"}, {"name", "carol"}})["ok"], true);
  std::string ignored;
  run_command("printf 'manual_height_m = 1.7\\nmanual_hieght_m = 1.8\\n' > '" + state + "/profiles/carol.toml'", ignored);
  const json typo = call_ok(d, {{"cmd", "profile"}, {"action", "set"}, {"name", "carol"}});
  EXPECT_EQ(typo["error"], state + "/profiles/carol.toml:2: unknown key 'manual_hieght_m' (measured_height_m, "
                                   "measured_wrist_span_m, manual_height_m, manual_wrist_span_m)");
  EXPECT_NEAR(call_ok(d, {{"cmd", "profile"}})["height_m"].get<double>(), 1.75, 0.01);
  EXPECT_EQ(d.stop(), 0);

  // Without a state directory nothing can be kept, and propriod says so.
  Daemon bare;
  ASSERT_TRUE(bare.start({"--fake=idle"})) << bare.log();
  std::string out;
  EXPECT_EQ(bare.proprio("profile save alice", out), 1);
  EXPECT_NE(out.find("proprio: propriod refused 'profile': profiles are not kept: propriod runs without a state "
                     "directory (start it with --state-dir DIR or a --config file)"),
            std::string::npos) << out;
  EXPECT_EQ(bare.stop(), 0);
}

}  // namespace
}  // namespace proprio::test
