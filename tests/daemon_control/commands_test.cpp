// devices, calibrate and recenter answered by a real propriod over its control socket.
#include <gtest/gtest.h>

#include <sys/mman.h>

#include <chrono>
#include <cmath>
#include <thread>

#include <glm/gtc/quaternion.hpp>

#include "daemon_process.hpp"
#include "proprio/daemon/control.hpp"
#include "proprio/shm.h"

namespace proprio::test {
namespace {

using nlohmann::json;

json call_ok(const Daemon& d, const json& request, int timeout_ms = 5000) {
  auto reply = d.call(request, timeout_ms);
  EXPECT_TRUE(reply.has_value()) << request.dump();
  return reply.value_or(json{{"ok", false}, {"error", "no reply"}});
}

TEST(ControlCommands, DevicesListsEverySlotWithRoleStateRateAndFlags) {
  Daemon d;
  ASSERT_TRUE(d.start({"--fake=idle"})) << d.log();
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // a second of reports for the rate
  const json reply = call_ok(d, {{"cmd", "devices"}});
  ASSERT_EQ(reply["ok"], true) << reply.dump();
  ASSERT_EQ(reply["devices"].size(), 3u) << reply.dump();
  std::vector<std::string> roles;
  for (const auto& dev : reply["devices"]) {
    roles.push_back(dev["role"]);
    EXPECT_EQ(dev["state"], "running") << dev.dump();
    EXPECT_GT(dev["reports"].get<std::uint64_t>(), 50u) << dev.dump();
    EXPECT_GT(dev["rate_hz"].get<double>(), 10.0) << dev.dump();
    EXPECT_FALSE(dev["serial"].get<std::string>().empty());
    const auto& flags = dev["flags"];
    EXPECT_NE(std::find(flags.begin(), flags.end(), "connected"), flags.end()) << dev.dump();
    EXPECT_NE(std::find(flags.begin(), flags.end(), "fake"), flags.end()) << dev.dump();
    EXPECT_TRUE(dev.contains("last_error"));
  }
  EXPECT_EQ(roles, (std::vector<std::string>{"head", "left hand", "right hand"}));

  // `proprio devices` shows the daemon's view before the local hidraw diagnosis.
  std::string out;
  EXPECT_EQ(d.proprio("devices", out), 0) << out;
  EXPECT_NE(out.find("propriod at " + d.socket() + ": 3 device slot(s)"), std::string::npos) << out;
  EXPECT_NE(out.find("FAKE-HMD-1"), std::string::npos) << out;
  EXPECT_NE(out.find("head"), std::string::npos) << out;
  EXPECT_EQ(d.stop(), 0);
}

TEST(ControlCommands, DevicesWithoutADaemonSaysSoAndStillDiagnosesLocally) {
  std::string out;
  const int rc = run(std::string(PROPRIO_BIN_DIR) + "/proprio devices --socket /tmp/proprio-no-such-socket", out);
  EXPECT_NE(out.find("propriod: not reachable (cannot connect to propriod at /tmp/proprio-no-such-socket"),
            std::string::npos) << out;
  EXPECT_EQ(rc, 1) << out;  // nothing plugged in here, and no daemon
}

// The next held T-pose answers `calibrate tpose`. The fake person holds one for ever, and the
// detector fires once per hold: pulling a controller out ends the hold, plugging it back
// starts the next one.
TEST(ControlCommands, CalibrateTposeAnswersWithTheNextHeldTpose) {
  Daemon d;
  ASSERT_TRUE(d.start({"--fake=tpose"})) << d.log();
  // Wait for the first hold to fire (however slowly this machine started the daemon).
  for (int i = 0; i < 400 && d.log().find("body calibrated: height") == std::string::npos; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_NE(d.log().find("body calibrated: height"), std::string::npos) << d.log();
  const json timeout = call_ok(d, {{"cmd", "calibrate"}, {"kind", "tpose"}, {"timeout_s", 1}});
  EXPECT_EQ(timeout["ok"], false);
  EXPECT_EQ(timeout["error"], "no T-pose held within 1 s: stand straight, arms out, still for 1 s");

  ASSERT_EQ(call_ok(d, {{"cmd", "fake"}, {"action", "unplug"}, {"device", "left"}})["ok"], true);
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  std::thread replug([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    std::string error;
    (void)proprio::daemon::control_call(d.socket(), {{"cmd", "fake"}, {"action", "replug"}, {"device", "left"}}, 2000, error);
  });
  std::string out;
  const int rc = d.proprio("calibrate tpose --timeout 20 --json", out);
  replug.join();
  ASSERT_EQ(rc, 0) << out << d.log();
  const json reply = json::parse(out.substr(out.find('{')));
  EXPECT_NEAR(reply["height_m"].get<double>(), 1.70, 0.08) << out;  // the fake person (1.75 m, skull-base ratio)
  EXPECT_GT(reply["arm_span_m"].get<double>(), 1.2) << out;
  EXPECT_NE(d.log().find("propriod: T-pose calibration: height"), std::string::npos) << d.log();
  EXPECT_EQ(d.stop(), 0);
}

TEST(ControlCommands, CalibrateTposeWithManualValuesSetsTheBody) {
  Daemon d;
  ASSERT_TRUE(d.start({"--fake=idle"})) << d.log();
  std::string out;
  ASSERT_EQ(d.proprio("calibrate tpose --height 1.9 --arm-span 1.6 --json", out), 0) << out;
  const json reply = json::parse(out.substr(out.find('{')));
  EXPECT_NEAR(reply["height_m"].get<double>(), 1.9, 1e-4);
  EXPECT_NEAR(reply["arm_span_m"].get<double>(), 1.6, 0.02);
  EXPECT_NEAR(reply["manual_height_m"].get<double>(), 1.9, 1e-4);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_NEAR(call_ok(d, {{"cmd", "status"}})["height_m"].get<double>(), 1.9, 1e-4);
  EXPECT_NE(d.log().find("propriod: body set by hand: height 1.90 m"), std::string::npos) << d.log();

  const json bad_height = call_ok(d, {{"cmd", "calibrate"}, {"kind", "tpose"}, {"height_m", 7}});
  EXPECT_EQ(bad_height["error"], "'height_m' must be a length in metres between 0.5 and 2.6, e.g. 1.75");
  const json bad_kind = call_ok(d, {{"cmd", "calibrate"}, {"kind", "sideways"}});
  EXPECT_EQ(bad_kind["error"], "calibrate kind 'sideways' is not 'tpose' or 'gyro'");
  const json bad_timeout = call_ok(d, {{"cmd", "calibrate"}, {"kind", "gyro"}, {"timeout_s", "soon"}});
  EXPECT_EQ(bad_timeout["error"], "'timeout_s' must be a number of seconds between 0 and 86400");
  EXPECT_EQ(d.stop(), 0);
}

TEST(ControlCommands, CalibrateGyroWaitsForRestOrSaysWhy) {
  Daemon still;
  ASSERT_TRUE(still.start({"--fake=tpose"})) << still.log();
  std::string out;
  ASSERT_EQ(still.proprio("calibrate gyro --timeout 20 --json", out), 0) << out << still.log();
  const json reply = json::parse(out.substr(out.find('{')));
  ASSERT_EQ(reply["devices"].size(), 3u) << out;
  for (const auto& dev : reply["devices"]) {
    EXPECT_EQ(dev["at_rest"], true) << out;
    EXPECT_EQ(dev["bias_converged"], true) << out;
    ASSERT_EQ(dev["gyro_bias_dps"].size(), 3u) << out;
    if (dev["role"] == "left hand") {
      // The fake PS Move's chip has a gyro bias of (0.02, -0.015, 0.01) rad/s
      // (device_streams.cpp): 1.54 deg/s whatever the axis order the parser reports.
      double norm2 = 0;
      for (const auto& v : dev["gyro_bias_dps"]) norm2 += v.get<double>() * v.get<double>();
      EXPECT_NEAR(std::sqrt(norm2), 1.54, 0.3) << out;
    }
  }
  const json none = call_ok(still, {{"cmd", "calibrate"}, {"kind", "gyro"}, {"device", "serial:NOPE"}});
  EXPECT_EQ(none["error"], "no device matches 'serial:NOPE' (see proprio devices)");
  EXPECT_EQ(still.stop(), 0);

  Daemon moving;
  ASSERT_TRUE(moving.start({"--fake=walk"})) << moving.log();
  const json busy = call_ok(moving, {{"cmd", "calibrate"}, {"kind", "gyro"}, {"timeout_s", 1}});
  EXPECT_EQ(busy["ok"], false);
  EXPECT_EQ(busy["error"], "devices not at rest within 1 s: put them down and keep them still");
  EXPECT_EQ(moving.stop(), 0);
}

// After `recenter` the head faces -Z at the origin in the ring, whichever way it faced before.
TEST(ControlCommands, RecenterPutsTheHeadAtTheOriginFacingForward) {
  Daemon d;
  ASSERT_TRUE(d.start({"--fake=turn"})) << d.log();
  // 2 s T-pose, then the person turns (about 90 degrees at the peak): wait until the headset
  // faces well away from -Z, whenever this machine gets there.
  proprio_shm_reader* reader = nullptr;
  ASSERT_EQ(proprio_shm_open(d.shm().c_str(), &reader, nullptr, 0), PROPRIO_SHM_OK);
  const auto head_yaw_deg = [&] {  // 0 until the T-pose (2 s = 1000 frames at 500 Hz) is over
    proprio_shm_frame f{};
    if (proprio_shm_read_latest(reader, &f) != PROPRIO_SHM_OK || f.frame_number < 1100) return 0.0f;
    const float* q = f.devices[0].pose.orientation_xyzw;
    const glm::vec3 fwd = glm::quat(q[3], q[0], q[1], q[2]) * glm::vec3(0.0f, 0.0f, -1.0f);
    return glm::degrees(std::atan2(-fwd.x, -fwd.z));
  };
  // At the peak of the turn the head is far round and nearly still (the check after the
  // recenter allows 3 degrees of further turning).
  bool at_peak = false;
  for (int i = 0; i < 200 && !at_peak; ++i) {
    const float before = head_yaw_deg();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const float now = head_yaw_deg();
    at_peak = std::fabs(now) >= 60.0f && std::fabs(now - before) < 1.0f;
  }
  ASSERT_TRUE(at_peak) << "the fake person never turned and paused\n" << d.log();
  std::string out;
  ASSERT_EQ(d.proprio("recenter --json", out), 0) << out;
  const json reply = json::parse(out.substr(out.find('{')));
  EXPECT_GT(std::fabs(reply["yaw_deg"].get<double>()), 45.0) << out;  // it really faced elsewhere
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  proprio_shm_frame f{};
  ASSERT_EQ(proprio_shm_read_latest(reader, &f), PROPRIO_SHM_OK);
  const proprio_shm_pose& head = f.devices[0].pose;  // the headset, recentered
  EXPECT_NEAR(head.position_m[0], 0.0, 0.02);
  EXPECT_NEAR(head.position_m[2], 0.0, 0.02);
  const glm::quat q(head.orientation_xyzw[3], head.orientation_xyzw[0], head.orientation_xyzw[1],
                    head.orientation_xyzw[2]);
  glm::vec3 fwd = q * glm::vec3(0.0f, 0.0f, -1.0f);
  fwd.y = 0.0f;
  fwd = glm::normalize(fwd);
  EXPECT_GT(-fwd.z, std::cos(3.0 * 3.14159265 / 180.0)) << "head forward " << fwd.x << " " << fwd.z;
  // The solved head joint sits a few cm behind the headset, near the origin too.
  EXPECT_LT(std::hypot(f.joints[5].position_m[0], f.joints[5].position_m[2]), 0.15);
  EXPECT_NE(d.log().find("propriod: recentered: heading"), std::string::npos) << d.log();
  proprio_shm_close(reader);
  EXPECT_EQ(d.stop(), 0);
}

TEST(ControlCommands, UnknownAndMalformedRequestsGetOneLine) {
  Daemon d;
  ASSERT_TRUE(d.start({"--fake=idle"})) << d.log();
  const json unknown = call_ok(d, {{"cmd", "dance"}});
  EXPECT_EQ(unknown["ok"], false);
  const std::string error = unknown["error"];
  for (const char* cmd : {"calibrate", "devices", "profile", "recenter", "record", "status"}) {
    EXPECT_NE(error.find(cmd), std::string::npos) << error;
  }
  EXPECT_EQ(call_ok(d, {{"cmd", "record"}, {"action", "rewind"}})["error"], "record action 'rewind' is not 'start' or 'stop'");
  EXPECT_EQ(d.stop(), 0);
}

}  // namespace
}  // namespace proprio::test
