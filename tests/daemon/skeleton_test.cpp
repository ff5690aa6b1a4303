// The walking skeleton end to end: `propriod --fake` in its own process, read by this one
// through libproprio_shm. The header must advertise the configured rate and the frames must
// come in order on its grid (never faster; speed itself is bench/'s business), the writer
// must be alive, the body must be where the fake person is, and SIGTERM must leave no
// segment behind.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <string>
#include <thread>

#include "proprio/shm.h"
#include "proprio_test/process.hpp"
#include "proprio_test/ring.hpp"
#include "proprio_test/temp_dir.hpp"

namespace {

using proprio::test::now_ns;
using proprio::test::open_ring;
using proprio::test::read_file;
using proprio::test::stop_process;
using proprio::test::TempDir;
using proprio::test::wait_until;
using proprio::test::write_file;

// A live writer's heartbeat is refreshed at >= 10 Hz; "alive" here allows a loaded machine
// seconds of scheduling delay, so only a writer that stopped fails.
constexpr std::int64_t kAliveWithinNs = 5'000'000'000;

pid_t start_daemon(const std::string& shm, const std::string& rate, const std::string& log) {
  return proprio::test::spawn_propriod({"--fake=demo", "--shm", shm, "--rate", rate}, log);
}

bool wait_frame(proprio_shm_reader* r, proprio_shm_frame& f, double seconds) {
  return wait_until([&] { return proprio_shm_read_latest(r, &f) == PROPRIO_SHM_OK; }, seconds);
}

class Skeleton : public ::testing::TestWithParam<int> {};

TEST_P(Skeleton, FakeDaemonPublishesAtTheConfiguredRateAndStopsCleanly) {
  const int rate = GetParam();
  TempDir dir("proprio-skeleton");
  const std::string shm = "proprio-skeleton-" + std::to_string(::getpid()) + "-" + std::to_string(rate);
  const pid_t pid = start_daemon(shm, std::to_string(rate), dir.file("log"));
  proprio_shm_reader* r = open_ring(shm, 20.0);
  ASSERT_NE(r, nullptr) << "propriod never published into /dev/shm/" << shm << "\n" << read_file(dir.file("log"));
  EXPECT_EQ(proprio::test::publish_rate_hz(r), static_cast<std::uint32_t>(rate)) << "the header's nominal rate";

  // Two seconds of the writer's own stamps, every frame in ring order: this process's
  // scheduling decides nothing. In order, strictly later each time, and never more frames
  // than the grid allows (a loaded machine only makes frames later).
  const proprio::test::FrameTrace trace = proprio::test::trace_frames(r, 2.0);
  ASSERT_GE(trace.span_s(), 2.0) << "the writer published for less than 2 s of its own time";
  EXPECT_TRUE(trace.in_order());
  const double span_s = trace.span_s();
  EXPECT_LE(trace.published(), proprio::test::grid_max_frames(rate, span_s))
      << trace.published() << " frames in " << span_s << " s at " << rate << " Hz";
  // A generous floor: a daemon that published only now and then (a stuck doorbell, a rate
  // read in the wrong unit) fails; a slow machine does not.
  EXPECT_GE(static_cast<double>(trace.published()), 0.2 * rate * span_s)
      << trace.published() << " frames in " << span_s << " s at " << rate << " Hz";
  EXPECT_EQ(proprio_shm_check_writer(r, 0, kAliveWithinNs), PROPRIO_SHM_OK) << proprio_shm_last_error(r);
  proprio_shm_frame f1{};
  ASSERT_EQ(proprio_shm_read_latest(r, &f1), PROPRIO_SHM_OK);
  EXPECT_GE(f1.frame_number, trace.numbers.back());

  // The body stands where the fake person is: the head joint below and near the headset,
  // feet on the floor, every joint flagged valid.
  const proprio_shm_device& hmd = f1.devices[PROPRIO_SHM_DEVICE_HEAD];
  EXPECT_TRUE(hmd.status & PROPRIO_SHM_DEV_CONNECTED);
  EXPECT_TRUE(hmd.status & PROPRIO_SHM_DEV_POSITION_TRACKED);
  const float* head = f1.joints[5].position_m;
  const float dx = head[0] - hmd.pose.position_m[0], dz = head[2] - hmd.pose.position_m[2];
  EXPECT_LT(std::sqrt(dx * dx + dz * dz), 0.25f);
  EXPECT_LT(head[1], hmd.pose.position_m[1] + 0.05f);
  EXPECT_GT(head[1], 0.8f);
  for (const int foot : {16, 20}) {
    EXPECT_GE(f1.joints[foot].position_m[1], -0.01f);
    EXPECT_LT(f1.joints[foot].position_m[1], 0.3f);
  }
  for (const proprio_shm_pose& j : f1.joints) EXPECT_TRUE(j.flags & PROPRIO_SHM_JOINT_VALID);
  proprio_shm_topology topo{};
  ASSERT_EQ(proprio_shm_read_topology(r, &topo), PROPRIO_SHM_OK);
  EXPECT_STREQ(topo.bones[0].name, "hips");
  EXPECT_STREQ(topo.bones[21].name, "rightToes");
  EXPECT_STREQ(topo.devices[0].name, "index-hmd");

  EXPECT_EQ(stop_process(pid), 0);
  EXPECT_EQ(proprio_shm_read_latest(r, &f1), PROPRIO_SHM_CLOSED);
  const int fd = ::shm_open(("/" + shm).c_str(), O_RDONLY, 0);
  EXPECT_LT(fd, 0) << "clean shutdown must remove the segment";
  if (fd >= 0) ::close(fd);
  ::shm_unlink(("/" + shm + ".lock").c_str());
  proprio_shm_close(r);
}

INSTANTIATE_TEST_SUITE_P(Rates, Skeleton, ::testing::Values(500, 90));

TEST(Skeleton, SecondDaemonOnTheSameNameIsRefused) {
  TempDir dir("proprio-skeleton-dup");
  const std::string shm = "proprio-skeleton-dup-" + std::to_string(::getpid());
  const pid_t first = start_daemon(shm, "200", dir.file("first.log"));
  proprio_shm_reader* r = open_ring(shm, 20.0, false);
  ASSERT_NE(r, nullptr) << read_file(dir.file("first.log"));
  const pid_t second = start_daemon(shm, "200", dir.file("second.log"));
  int status = 0;
  ::waitpid(second, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) != 0) << read_file(dir.file("second.log"));
  // Refused for the reason under test, not failing for some other one.
  EXPECT_NE(read_file(dir.file("second.log")).find("already publishes '" + shm + "'"), std::string::npos)
      << read_file(dir.file("second.log"));
  proprio_shm_frame f{};
  EXPECT_TRUE(wait_frame(r, f, 10.0)) << "the first daemon must keep publishing";
  EXPECT_EQ(stop_process(first), 0);
  ::shm_unlink(("/" + shm + ".lock").c_str());
  proprio_shm_close(r);
}

// Gyro biases are kept per device serial in the state directory and restored at the next start.
TEST(Skeleton, GyroBiasIsKeptPerSerialAcrossRestarts) {
  TempDir state("proprio-state");
  const std::string dir = state.path();
  const std::string shm = "proprio-skeleton-bias-" + std::to_string(::getpid());
  const std::string cmd = std::string(PROPRIO_BIN_DIR) + "/propriod --fake=tpose --deterministic --seconds 3 --shm " +
                          shm + " --state-dir " + dir + " --seed 3 2>" + dir + "/log";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_file(dir + "/log");
  const std::string text = read_file(dir + "/gyro-bias.txt");
  ASSERT_FALSE(text.empty()) << "no gyro-bias.txt after a clean stop";
  EXPECT_NE(text.find("FAKE-HMD-3"), std::string::npos) << text;
  EXPECT_NE(text.find("FAKE-RIGHT-3"), std::string::npos) << text;
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_file(dir + "/log");
  const std::string log = read_file(dir + "/log");
  EXPECT_NE(log.find("restored the gyro bias of 3 devices"), std::string::npos) << log;
  ::shm_unlink(("/" + shm + ".lock").c_str());
}

// The fake person's headset sits at their eyes (0.936 of stature, the rig's anthropometry):
// the T-pose at the start of `idle` must calibrate the body to their stature, for short and
// tall users alike (the default solver configuration, as a real headset gets).
TEST(Skeleton, FakeIdleCalibratesToTheFakeUsersHeight) {
  for (const double height_m : {1.5, 1.75, 2.0}) {
    TempDir state("proprio-calib");
    const std::string dir = state.path();
    const std::string shm = "proprio-skeleton-calib-" + std::to_string(::getpid());
    char h[16];
    std::snprintf(h, sizeof h, "%.2f", height_m);
    const std::string cmd = std::string(PROPRIO_BIN_DIR) + "/propriod --fake=idle --deterministic --seconds 3 --height " +
                            h + " --shm " + shm + " --state-dir " + dir + " --seed 1 2>" + dir + "/log";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << read_file(dir + "/log");
    const std::string log = read_file(dir + "/log");
    const std::string key = "body calibrated: height ";
    const std::size_t at = log.find(key);
    ASSERT_NE(at, std::string::npos) << log;
    const double calibrated_m = std::strtod(log.c_str() + at + key.size(), nullptr);
    EXPECT_NEAR(calibrated_m, height_m, 0.0101) << log;  // logged to the cm
    ::shm_unlink(("/" + shm + ".lock").c_str());
  }
}

// SIGHUP re-reads the configuration and keeps the ring (same generation, frames continue);
// a broken file is reported and changes nothing.
TEST(Skeleton, SighupReloadsTheConfigAndKeepsTheRing) {
  TempDir tmp("proprio-hup");
  const std::string dir = tmp.path();
  const std::string shm = "proprio-skeleton-hup-" + std::to_string(::getpid());
  const std::string cfg = dir + "/propriod.toml";
  const std::string good = "[fake]\nenabled = true\nscenario = \"idle\"\n\n[shm]\nname = \"" + shm +
                           "\"\n\n[paths]\nstate_dir = \"" + dir + "/state\"\n";
  write_file(cfg, good);
  const pid_t pid = proprio::test::spawn_propriod({"--config", cfg, "--control-socket", dir + "/ctl"}, dir + "/log");
  proprio_shm_reader* r = open_ring(shm, 20.0);
  ASSERT_NE(r, nullptr) << read_file(dir + "/log");
  proprio_shm_frame f0{}, f1{};
  ASSERT_EQ(proprio_shm_read_latest(r, &f0), PROPRIO_SHM_OK);
  const std::uint64_t generation = proprio_shm_generation(r);

  // Each reload is waited for by its log line, not a fixed sleep.
  const auto logged = [&](const char* text) {
    return wait_until([&] { return read_file(dir + "/log").find(text) != std::string::npos; }, 20.0, 10);
  };
  ::kill(pid, SIGHUP);
  EXPECT_TRUE(logged("reloaded; the ring stays")) << read_file(dir + "/log");
  write_file(cfg, good + "[solver]\nrate_hz = \"fast\"\n");
  ::kill(pid, SIGHUP);
  EXPECT_TRUE(logged("keeping the running configuration")) << read_file(dir + "/log");

  // Frames continue after both reloads.
  EXPECT_TRUE(wait_until([&] {
    return proprio_shm_read_latest(r, &f1) == PROPRIO_SHM_OK && f1.frame_number > f0.frame_number;
  }, 20.0));
  EXPECT_EQ(proprio_shm_generation(r), generation) << "a reload must not restart the writer";
  EXPECT_EQ(proprio_shm_check_writer(r, 0, kAliveWithinNs), PROPRIO_SHM_OK);
  EXPECT_EQ(stop_process(pid), 0);
  const std::string log = read_file(dir + "/log");
  EXPECT_NE(log.find("must be an integer"), std::string::npos) << log;
  proprio_shm_close(r);
  ::shm_unlink(("/" + shm + ".lock").c_str());
}

}  // namespace
