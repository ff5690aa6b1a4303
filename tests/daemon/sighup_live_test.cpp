// SIGHUP applies the solver rate and the [devices] filter while running: the ring stays (same
// generation), the publish rate follows the new rate_hz, a device the new filter excludes is
// closed (degraded in the frame) and comes back when the filter lets it in again.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <thread>

#include "proprio/shm.h"
#include "process_util.hpp"

namespace {

using proprio::test::now_ns;
using proprio::test::read_file;
using proprio::test::write_file;

bool wait_for(proprio_shm_reader* r, const std::function<bool(const proprio_shm_frame&)>& pred, double seconds) {
  const std::int64_t deadline = now_ns() + static_cast<std::int64_t>(seconds * 1e9);
  proprio_shm_frame f{};
  while (now_ns() < deadline) {
    if (proprio_shm_read_latest(r, &f) == PROPRIO_SHM_OK && pred(f)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

// Frames per second from the writer's own publish stamps over ~1 s.
double measured_rate(proprio_shm_reader* r) {
  proprio_shm_frame a{}, b{};
  if (proprio_shm_read_latest(r, &a) != PROPRIO_SHM_OK) return 0;
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  if (proprio_shm_read_latest(r, &b) != PROPRIO_SHM_OK) return 0;
  return static_cast<double>(b.frame_number - a.frame_number) /
         (static_cast<double>(b.publish_time_ns - a.publish_time_ns) * 1e-9);
}

bool left_connected(const proprio_shm_frame& f) {
  return (f.devices[PROPRIO_SHM_DEVICE_LEFT].status & PROPRIO_SHM_DEV_CONNECTED) != 0;
}

TEST(SighupLive, NewRateAndDeviceFilterApplyWithoutRestartingTheRing) {
  char tmpl[] = "/tmp/proprio-hup-live-XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  const std::string dir = tmpl;
  const std::string shm = "proprio-hup-live-" + std::to_string(::getpid());
  const std::string cfg = dir + "/propriod.toml";
  const std::string base = "[fake]\nenabled = true\nscenario = \"idle\"\nseed = 7\n\n[shm]\nname = \"" + shm +
                           "\"\n\n[paths]\nstate_dir = \"" + dir + "/state\"\n\n";
  write_file(cfg, base + "[solver]\nrate_hz = 200\n");
  const pid_t pid = proprio::test::spawn_propriod({"--config", cfg, "--control-socket", dir + "/ctl"}, dir + "/log");
  proprio_shm_reader* r = nullptr;
  const std::int64_t deadline = now_ns() + 20'000'000'000;
  while (now_ns() < deadline && proprio_shm_open(shm.c_str(), &r, nullptr, 0) != PROPRIO_SHM_OK) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_NE(r, nullptr) << read_file(dir + "/log");
  ASSERT_TRUE(wait_for(r, left_connected, 20.0)) << read_file(dir + "/log");
  const std::uint64_t generation = proprio_shm_generation(r);
  EXPECT_NEAR(measured_rate(r), 200.0, 20.0);
  EXPECT_EQ(__atomic_load_n(&proprio_shm_header_of(r)->publish_rate_hz, __ATOMIC_ACQUIRE), 200u);

  // The fake PS Move's serial for seed 7 (fake_rig.cpp): excluded, and a slower solver.
  write_file(cfg, base + "[solver]\nrate_hz = 100\n\n[devices]\nignore = [\"serial:fa:ce:00:00:00:7\"]\n");
  ::kill(pid, SIGHUP);
  EXPECT_TRUE(wait_for(r, [](const proprio_shm_frame& f) {
    return !left_connected(f) && (f.frame_flags & PROPRIO_SHM_FRAME_LEFT_DEGRADED);
  }, 3.0)) << read_file(dir + "/log");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_NEAR(measured_rate(r), 100.0, 10.0);
  EXPECT_EQ(__atomic_load_n(&proprio_shm_header_of(r)->publish_rate_hz, __ATOMIC_ACQUIRE), 100u)
      << "the header advertises the new nominal rate";

  // Let it in again: it is opened and streams.
  write_file(cfg, base + "[solver]\nrate_hz = 100\n");
  ::kill(pid, SIGHUP);
  EXPECT_TRUE(wait_for(r, left_connected, 3.0)) << read_file(dir + "/log");
  // Connected is set when a reader takes the session; streaming means fused samples arrive.
  proprio_shm_frame reopened{};
  ASSERT_EQ(proprio_shm_read_latest(r, &reopened), PROPRIO_SHM_OK);
  const std::int64_t t0 = reopened.devices[PROPRIO_SHM_DEVICE_LEFT].sample_time_ns;
  EXPECT_TRUE(wait_for(r, [t0](const proprio_shm_frame& f) {
    const auto& d = f.devices[PROPRIO_SHM_DEVICE_LEFT];
    return (d.status & PROPRIO_SHM_DEV_ORIENTATION_TRACKED) && d.sample_time_ns > t0 + 100'000'000;
  }, 3.0)) << "the re-accepted device must stream again\n" << read_file(dir + "/log");
  EXPECT_EQ(proprio_shm_generation(r), generation) << "a reload must not restart the writer";
  EXPECT_EQ(proprio_shm_check_writer(r, 0, 0), PROPRIO_SHM_OK);

  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  const std::string log = read_file(dir + "/log");
  EXPECT_NE(log.find("solver rate now 100 Hz"), std::string::npos) << log;
  EXPECT_NE(log.find("now excluded by [devices]"), std::string::npos) << log;
  proprio_shm_close(r);
  std::system(("rm -rf '" + dir + "'").c_str());
  ::shm_unlink(("/" + shm + ".lock").c_str());
}

}  // namespace
