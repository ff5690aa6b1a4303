// propriod without --fake on a machine with no supported device (CI, containers): it must
// start anyway, tell systemd READY after the enumeration, publish heartbeats into a live
// ring, say in one line that it waits for a headset, and stop cleanly.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>

#include "proprio/daemon/control.hpp"
#include "proprio/shm.h"
#include "proprio_test/process.hpp"
#include "proprio_test/ring.hpp"
#include "proprio_test/temp_dir.hpp"

namespace {

using proprio::test::now_ns;
using proprio::test::read_file;

TEST(HardwareMode, StartsWithoutDevicesPublishesHeartbeatsAndWaitsForAHeadset) {
  const proprio::test::TempDir dir("proprio-hw");
  const std::string shm = "proprio-hw-" + std::to_string(::getpid());
  const std::string socket = dir.file("control");
  const std::string notify = dir.file("notify");
  const std::string log = dir.file("propriod.log");
  // Every supported device ignored, so the test means the same on a machine that has one.
  const std::string config =
      dir.write("propriod.toml", "[devices]\nuse = [\"serial:nothing-matches-this\"]\n\n[shm]\nname = \"" + shm + "\"\n");
  // A stand-in for systemd's notify socket.
  const int nfd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  ASSERT_GE(nfd, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, notify.c_str(), sizeof addr.sun_path - 1);
  ::unlink(notify.c_str());
  ASSERT_EQ(::bind(nfd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);

  const pid_t pid = proprio::test::spawn_propriod({"--config", config, "--control-socket", socket}, log,
                                                  {{"NOTIFY_SOCKET", notify}});

  // READY=1 arrives (after the enumeration).
  std::string notified;
  const std::int64_t deadline = now_ns() + 20'000'000'000;
  while (now_ns() < deadline && notified.find("READY=1") == std::string::npos) {
    timeval tv{0, 100'000};
    ::setsockopt(nfd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    char buf[512];
    const ssize_t n = ::recv(nfd, buf, sizeof buf, 0);
    if (n > 0) notified.append(buf, static_cast<std::size_t>(n)).append("\n");
  }
  EXPECT_NE(notified.find("READY=1"), std::string::npos) << notified << read_file(log);

  proprio_shm_reader* r = proprio::test::open_ring(shm, 20.0, false);
  ASSERT_NE(r, nullptr) << read_file(log);
  // Alive: the heartbeat moves on (two different stamps), live, but no frame: nothing to
  // solve without a head.
  const auto heartbeat = [&] { return __atomic_load_n(&proprio_shm_header_of(r)->heartbeat_ns, __ATOMIC_ACQUIRE); };
  const std::int64_t first_beat = heartbeat();
  EXPECT_TRUE(proprio::test::wait_until([&] { return heartbeat() != first_beat; }, 20.0, 10))
      << "the heartbeat never moved\n" << read_file(log);
  EXPECT_EQ(proprio_shm_check_writer(r, 0, 5'000'000'000), PROPRIO_SHM_OK) << proprio_shm_last_error(r);
  proprio_shm_frame f{};
  EXPECT_NE(proprio_shm_read_latest(r, &f), PROPRIO_SHM_OK);

  std::string error;
  const auto status = proprio::daemon::control_call(socket, {{"cmd", "status"}}, 5000, error);
  ASSERT_TRUE(status.has_value()) << error;
  EXPECT_TRUE(status->value("ok", false));
  EXPECT_EQ(status->value("devices_running", -1), 0);
  EXPECT_EQ(status->value("source", ""), "devices");
  const auto fake = proprio::daemon::control_call(socket, {{"cmd", "fake"}, {"action", "unplug"}, {"device", "left"}},
                                                  5000, error);
  ASSERT_TRUE(fake.has_value()) << error;
  EXPECT_FALSE(fake->value("ok", true)) << "no fake controls on real hardware";

  ::kill(pid, SIGTERM);
  int wstatus = 0;
  ::waitpid(pid, &wstatus, 0);
  EXPECT_TRUE(WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 0) << read_file(log);
  const std::string text = read_file(log);
  EXPECT_NE(text.find("waiting for a headset (no supported device found; see `proprio devices`)"), std::string::npos)
      << text;
  EXPECT_EQ(text.find("not wired"), std::string::npos) << text;
  EXPECT_EQ(proprio_shm_read_latest(r, &f), PROPRIO_SHM_CLOSED);
  proprio_shm_close(r);
  ::close(nfd);
  ::shm_unlink(("/" + shm + ".lock").c_str());
}

}  // namespace
