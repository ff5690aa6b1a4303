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
#include "proprio_test/ring.hpp"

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
  // Rates are measured over a second of reports: wait until every slot has one.
  json reply;
  EXPECT_TRUE(wait_until([&] {
    reply = call_ok(d, {{"cmd", "devices"}});
    if (reply["ok"] != true || reply["devices"].size() != 3u) return false;
    for (const auto& dev : reply["devices"]) {
      if (dev["rate_hz"].get<double>() <= 0.0 || dev["reports"].get<std::uint64_t>() <= 50u) return false;
    }
    return true;
  }, 30.0, 50)) << reply.dump();
  ASSERT_EQ(reply["ok"], true) << reply.dump();
  ASSERT_EQ(reply["devices"].size(), 3u) << reply.dump();
  std::vector<std::string> roles;
  for (const auto& dev : reply["devices"]) {
    roles.push_back(dev["role"]);
    EXPECT_EQ(dev["state"], "running") << dev.dump();
    EXPECT_GT(dev["reports"].get<std::uint64_t>(), 50u) << dev.dump();
    EXPECT_GT(dev["rate_hz"].get<double>(), 0.0) << dev.dump();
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
  const int rc = run_command(std::string(PROPRIO_BIN_DIR) + "/proprio devices --socket /tmp/proprio-no-such-socket", out);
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
  ASSERT_TRUE(wait_until([&] { return d.log().find("body calibrated: height") != std::string::npos; }, 30.0, 50))
      << d.log();
  const json timeout = call_ok(d, {{"cmd", "calibrate"}, {"kind", "tpose"}, {"timeout_s", 1}});
  EXPECT_EQ(timeout["ok"], false);
  EXPECT_EQ(timeout["error"], "no T-pose held within 1 s: stand straight, arms out, still for 1 s");

  // End the hold: once a frame shows the left hand lost (from the arm model, not at shoulder
  // height) the solver has seen the pose broken.
  proprio_shm_reader* reader = open_ring(d.shm(), 20.0);
  ASSERT_NE(reader, nullptr);
  ASSERT_EQ(call_ok(d, {{"cmd", "fake"}, {"action", "unplug"}, {"device", "left"}})["ok"], true);
  proprio_shm_frame f{};
  ASSERT_TRUE(wait_until([&] {
    return proprio_shm_read_latest(reader, &f) == PROPRIO_SHM_OK && (f.frame_flags & PROPRIO_SHM_FRAME_LEFT_DEGRADED);
  }, 20.0)) << d.log();
  proprio_shm_close(reader);
  // The request is in (its baseline taken) before the replug starts the next hold: the server
  // handles a connection's lines in order, so the status reply behind it proves it.
  daemon::ControlConnection c;
  std::string error;
  ASSERT_TRUE(c.connect(d.socket(), error)) << error;
  ASSERT_TRUE(c.send({{"cmd", "calibrate"}, {"kind", "tpose"}, {"timeout_s", 60}}, -1, error)) << error;
  ASSERT_TRUE(c.send({{"cmd", "status"}}, -1, error)) << error;
  const auto status = c.receive(20'000, error);
  ASSERT_TRUE(status.has_value()) << error;
  ASSERT_TRUE(status->contains("pid")) << "the status reply comes first: " << status->dump();
  ASSERT_EQ(call_ok(d, {{"cmd", "fake"}, {"action", "replug"}, {"device", "left"}})["ok"], true);
  const auto calibrated = c.receive(90'000, error);
  ASSERT_TRUE(calibrated.has_value()) << error << d.log();
  const json& reply = *calibrated;
  ASSERT_EQ(reply["ok"], true) << reply.dump() << d.log();
  EXPECT_NEAR(reply["height_m"].get<double>(), 1.70, 0.08) << reply.dump();  // the fake person (1.75 m, skull-base ratio)
  EXPECT_GT(reply["arm_span_m"].get<double>(), 1.2) << reply.dump();
  EXPECT_NE(d.log().find("propriod: T-pose calibration: height"), std::string::npos) << d.log();

  // The CLI prints the same reply as JSON (here with manual values: no hold to wait for).
  std::string out;
  const int rc = d.proprio("calibrate tpose --height 1.8 --json", out);
  ASSERT_EQ(rc, 0) << out << d.log();
  EXPECT_NEAR(json::parse(out.substr(out.find('{')))["height_m"].get<double>(), 1.8, 1e-4) << out;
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
  // status reports the body of the frames the solver publishes from then on.
  double status_height_m = 0.0;
  EXPECT_TRUE(wait_until([&] {
    status_height_m = call_ok(d, {{"cmd", "status"}})["height_m"].get<double>();
    return std::fabs(status_height_m - 1.9) < 1e-4;
  }, 20.0, 10)) << status_height_m;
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
  bool checked_left_bias = false;  // the bias check below must not be skipped by a role rename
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
      checked_left_bias = true;
    }
  }
  EXPECT_TRUE(checked_left_bias) << "no 'left hand' device in the reply: " << out;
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
  proprio_shm_reader* reader = open_ring(d.shm(), 20.0);
  ASSERT_NE(reader, nullptr) << d.log();
  const auto yaw_deg_of = [](const proprio_shm_pose& pose) {
    const float* q = pose.orientation_xyzw;
    const glm::vec3 fwd = glm::quat(q[3], q[0], q[1], q[2]) * glm::vec3(0.0f, 0.0f, -1.0f);
    return glm::degrees(std::atan2(-fwd.x, -fwd.z));
  };
  // The head's yaw and the writer's stamp of the newest frame; nothing until the T-pose
  // (2 s = 1000 frames at 500 Hz) is over.
  const auto head_now = [&](float& yaw_deg, std::int64_t& t_ns) {
    proprio_shm_frame f{};
    if (proprio_shm_read_latest(reader, &f) != PROPRIO_SHM_OK || f.frame_number < 1100) return false;
    yaw_deg = yaw_deg_of(f.devices[0].pose);
    t_ns = static_cast<std::int64_t>(f.publish_time_ns);
    return true;
  };
  // At the peak of the turn the head is far round and nearly still: its turn rate between two
  // frames, by their own stamps, under 20 deg/s (however long this process took between them).
  float yaw_before = 0.0f, yaw_after = 0.0f;
  std::int64_t t_before = 0, t_after = 0;
  const bool at_peak = wait_until([&] {
    if (!head_now(yaw_before, t_before)) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (!head_now(yaw_after, t_after) || t_after <= t_before) return false;
    const double rate_dps = std::fabs(yaw_after - yaw_before) / (static_cast<double>(t_after - t_before) * 1e-9);
    return std::fabs(yaw_after) >= 60.0f && rate_dps < 20.0;
  }, 60.0, 0);
  ASSERT_TRUE(at_peak) << "the fake person never turned and paused\n" << d.log();
  proprio::test::skip_to_newest(reader);
  std::string out;
  ASSERT_EQ(d.proprio("recenter --json", out), 0) << out;
  const json reply = json::parse(out.substr(out.find('{')));
  EXPECT_GT(std::fabs(reply["yaw_deg"].get<double>()), 45.0) << out;  // it really faced elsewhere
  // The solver applies the recenter before solving the frame of its tick and replies after:
  // the first recentered frame, in ring order, is at most one past the newest at the reply.
  // Frames before the recenter face 45+ degrees away, so only recentered ones match.
  proprio_shm_frame newest{};
  ASSERT_EQ(proprio_shm_read_latest(reader, &newest), PROPRIO_SHM_OK);
  proprio_shm_frame f{};
  const auto forward_at_origin = [&](const proprio_shm_frame& frame) {
    const proprio_shm_pose& head = frame.devices[0].pose;  // the headset, recentered
    return std::fabs(yaw_deg_of(head)) < 3.0f && std::hypot(head.position_m[0], head.position_m[2]) < 0.02f;
  };
  ASSERT_TRUE(proprio::test::next_frame_where(reader, forward_at_origin, 20.0, f))
      << "no frame after the recenter has the head at the origin facing -Z";
  EXPECT_LE(f.frame_number, newest.frame_number + 1) << "the recenter took effect late";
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
