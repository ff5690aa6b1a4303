// The walking skeleton end to end: `propriod --fake` in its own process, read by this one
// through libproprio_shm. Frames must advance at the configured rate (+-10 %), the
// heartbeat must be fresh, the body must be where the fake person is, and SIGTERM must
// leave no segment behind.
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
#include "process_util.hpp"

namespace {

using proprio::test::now_ns;

pid_t start_daemon(const std::string& shm, const std::string& rate) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const std::string bin = std::string(PROPRIO_BIN_DIR) + "/propriod";
    ::execl(bin.c_str(), bin.c_str(), "--fake=demo", "--shm", shm.c_str(), "--rate", rate.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

proprio_shm_reader* wait_open(const std::string& shm, double seconds) {
  const std::int64_t deadline = now_ns() + static_cast<std::int64_t>(seconds * 1e9);
  while (now_ns() < deadline) {
    proprio_shm_reader* r = nullptr;
    if (proprio_shm_open(shm.c_str(), &r, nullptr, 0) == PROPRIO_SHM_OK) return r;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return nullptr;
}

bool wait_frame(proprio_shm_reader* r, proprio_shm_frame& f, double seconds) {
  const std::int64_t deadline = now_ns() + static_cast<std::int64_t>(seconds * 1e9);
  while (now_ns() < deadline) {
    if (proprio_shm_read_latest(r, &f) == PROPRIO_SHM_OK) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

int stop_daemon(pid_t pid) {
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

class Skeleton : public ::testing::TestWithParam<int> {};

TEST_P(Skeleton, FakeDaemonPublishesAtTheConfiguredRateAndStopsCleanly) {
  const int rate = GetParam();
  const std::string shm = "proprio-skeleton-" + std::to_string(::getpid()) + "-" + std::to_string(rate);
  const pid_t pid = start_daemon(shm, std::to_string(rate));
  proprio_shm_reader* r = wait_open(shm, 20.0);
  ASSERT_NE(r, nullptr) << "propriod never created /dev/shm/" << shm;
  proprio_shm_frame f0{}, f1{};
  ASSERT_TRUE(wait_frame(r, f0, 20.0)) << "no frame within 20 s";
  std::this_thread::sleep_for(std::chrono::seconds(2));
  ASSERT_EQ(proprio_shm_read_latest(r, &f1), PROPRIO_SHM_OK);

  // Rate from the writer's own publish stamps: the reader's scheduling does not matter.
  const double dt_s = static_cast<double>(f1.publish_time_ns - f0.publish_time_ns) * 1e-9;
  ASSERT_GT(dt_s, 1.5);
  const double measured = static_cast<double>(f1.frame_number - f0.frame_number) / dt_s;
  EXPECT_NEAR(measured, rate, 0.10 * rate) << "measured " << measured << " Hz";
  EXPECT_EQ(proprio_shm_check_writer(r, 0, 250'000'000), PROPRIO_SHM_OK) << proprio_shm_last_error(r);
  EXPECT_LT(now_ns() - f1.publish_time_ns, 250'000'000);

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

  EXPECT_EQ(stop_daemon(pid), 0);
  EXPECT_EQ(proprio_shm_read_latest(r, &f1), PROPRIO_SHM_CLOSED);
  const int fd = ::shm_open(("/" + shm).c_str(), O_RDONLY, 0);
  EXPECT_LT(fd, 0) << "clean shutdown must remove the segment";
  if (fd >= 0) ::close(fd);
  ::shm_unlink(("/" + shm + ".lock").c_str());
  proprio_shm_close(r);
}

INSTANTIATE_TEST_SUITE_P(Rates, Skeleton, ::testing::Values(500, 90));

TEST(Skeleton, SecondDaemonOnTheSameNameIsRefused) {
  const std::string shm = "proprio-skeleton-dup-" + std::to_string(::getpid());
  const pid_t first = start_daemon(shm, "200");
  proprio_shm_reader* r = wait_open(shm, 20.0);
  ASSERT_NE(r, nullptr);
  const pid_t second = start_daemon(shm, "200");
  int status = 0;
  ::waitpid(second, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) != 0);
  proprio_shm_frame f{};
  EXPECT_TRUE(wait_frame(r, f, 10.0)) << "the first daemon must keep publishing";
  EXPECT_EQ(stop_daemon(first), 0);
  ::shm_unlink(("/" + shm + ".lock").c_str());
  proprio_shm_close(r);
}

}  // namespace

namespace {

// Gyro biases are kept per device serial in the state directory and restored at the next start.
TEST(Skeleton, GyroBiasIsKeptPerSerialAcrossRestarts) {
  char tmpl[] = "/tmp/proprio-state-XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  const std::string dir = tmpl;
  const std::string shm = "proprio-skeleton-bias-" + std::to_string(::getpid());
  const std::string cmd = std::string(PROPRIO_BIN_DIR) + "/propriod --fake=tpose --deterministic --seconds 3 --shm " +
                          shm + " --state-dir " + dir + " --seed 3 2>" + dir + "/log";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::FILE* f = std::fopen((dir + "/gyro-bias.txt").c_str(), "r");
  ASSERT_NE(f, nullptr) << "no gyro-bias.txt after a clean stop";
  char buf[4096] = {};
  const std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
  std::fclose(f);
  const std::string text(buf, n);
  EXPECT_NE(text.find("FAKE-HMD-3"), std::string::npos) << text;
  EXPECT_NE(text.find("FAKE-RIGHT-3"), std::string::npos) << text;
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  f = std::fopen((dir + "/log").c_str(), "r");
  ASSERT_NE(f, nullptr);
  const std::size_t m = std::fread(buf, 1, sizeof buf - 1, f);
  std::fclose(f);
  EXPECT_NE(std::string(buf, m).find("restored the gyro bias of 3 devices"), std::string::npos)
      << std::string(buf, m);
  std::system(("rm -rf '" + dir + "'").c_str());
  ::shm_unlink(("/" + shm + ".lock").c_str());
}

}  // namespace

namespace {

using proprio::test::read_file;
using proprio::test::write_file;

// SIGHUP re-reads the configuration and keeps the ring (same generation, frames continue);
// a broken file is reported and changes nothing.
TEST(Skeleton, SighupReloadsTheConfigAndKeepsTheRing) {
  char tmpl[] = "/tmp/proprio-hup-XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  const std::string dir = tmpl;
  const std::string shm = "proprio-skeleton-hup-" + std::to_string(::getpid());
  const std::string cfg = dir + "/propriod.toml";
  const std::string good = "[fake]\nenabled = true\nscenario = \"idle\"\n\n[shm]\nname = \"" + shm +
                           "\"\n\n[paths]\nstate_dir = \"" + dir + "/state\"\n";
  write_file(cfg, good);
  const pid_t pid = proprio::test::spawn_propriod({"--config", cfg, "--control-socket", dir + "/ctl"}, dir + "/log");
  proprio_shm_reader* r = wait_open(shm, 20.0);
  ASSERT_NE(r, nullptr) << read_file(dir + "/log");
  proprio_shm_frame f0{}, f1{};
  ASSERT_TRUE(wait_frame(r, f0, 20.0));
  const std::uint64_t generation = proprio_shm_generation(r);

  ::kill(pid, SIGHUP);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  write_file(cfg, good + "[solver]\nrate_hz = \"fast\"\n");
  ::kill(pid, SIGHUP);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));

  ASSERT_EQ(proprio_shm_read_latest(r, &f1), PROPRIO_SHM_OK);
  EXPECT_GT(f1.frame_number, f0.frame_number);
  EXPECT_EQ(proprio_shm_generation(r), generation) << "a reload must not restart the writer";
  EXPECT_EQ(proprio_shm_check_writer(r, 0, 0), PROPRIO_SHM_OK);
  EXPECT_EQ(stop_daemon(pid), 0);
  const std::string log = read_file(dir + "/log");
  EXPECT_NE(log.find("reloaded; the ring stays"), std::string::npos) << log;
  EXPECT_NE(log.find("must be an integer"), std::string::npos) << log;
  EXPECT_NE(log.find("keeping the running configuration"), std::string::npos) << log;
  proprio_shm_close(r);
  std::system(("rm -rf '" + dir + "'").c_str());
  ::shm_unlink(("/" + shm + ".lock").c_str());
}

}  // namespace
