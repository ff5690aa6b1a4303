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
#include "process_util.hpp"

namespace {

using proprio::test::now_ns;
using proprio::test::read_file;

TEST(HardwareMode, StartsWithoutDevicesPublishesHeartbeatsAndWaitsForAHeadset) {
  const std::string tag = std::to_string(::getpid());
  const std::string shm = "proprio-hw-" + tag;
  const std::string socket = "/tmp/proprio-hw-" + tag + ".sock";
  const std::string notify = "/tmp/proprio-hw-" + tag + ".notify";
  const std::string log = "/tmp/proprio-hw-" + tag + ".log";
  const std::string config = "/tmp/proprio-hw-" + tag + ".toml";
  {
    // Every supported device ignored, so the test means the same on a machine that has one.
    std::FILE* f = std::fopen(config.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fprintf(f, "[devices]\nuse = [\"serial:nothing-matches-this\"]\n\n[shm]\nname = \"%s\"\n", shm.c_str());
    std::fclose(f);
  }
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

  proprio_shm_reader* r = nullptr;
  while (now_ns() < deadline && proprio_shm_open(shm.c_str(), &r, nullptr, 0) != PROPRIO_SHM_OK) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_NE(r, nullptr) << read_file(log);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  // Alive (fresh heartbeat), live, but no frame: nothing to solve without a head.
  EXPECT_EQ(proprio_shm_check_writer(r, 0, 250'000'000), PROPRIO_SHM_OK) << proprio_shm_last_error(r);
  proprio_shm_frame f{};
  EXPECT_NE(proprio_shm_read_latest(r, &f), PROPRIO_SHM_OK);

  std::string error;
  const auto status = proprio::daemon::control_call(socket, {{"cmd", "status"}}, 2000, error);
  ASSERT_TRUE(status.has_value()) << error;
  EXPECT_TRUE(status->value("ok", false));
  EXPECT_EQ(status->value("devices_running", -1), 0);
  EXPECT_EQ(status->value("source", ""), "devices");
  const auto fake = proprio::daemon::control_call(socket, {{"cmd", "fake"}, {"action", "unplug"}, {"device", "left"}},
                                                  2000, error);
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
  ::unlink(notify.c_str());
  ::unlink(config.c_str());
  ::unlink(log.c_str());
  ::shm_unlink(("/" + shm + ".lock").c_str());
}

}  // namespace
