// sd_notify messages as systemd would receive them, on a datagram socket of our own.
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>

#include "proprio/daemon/notify.hpp"
#include "proprio_test/temp_dir.hpp"

namespace proprio::daemon {
namespace {

class NotifyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = dir_.path() + "/notify";
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::strcpy(addr.sun_path, path_.c_str());
    ASSERT_EQ(::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr), 0);
    ::setenv("NOTIFY_SOCKET", path_.c_str(), 1);
  }
  void TearDown() override {
    ::unsetenv("NOTIFY_SOCKET");
    ::unsetenv("WATCHDOG_USEC");
    ::unsetenv("WATCHDOG_PID");
    if (fd_ >= 0) ::close(fd_);
  }
  std::string receive() {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 1000) != 1) return "<nothing>";
    char buffer[512];
    const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
    return n > 0 ? std::string(buffer, static_cast<std::size_t>(n)) : "<error>";
  }
  test::TempDir dir_;
  std::string path_;
  int fd_ = -1;
};

TEST_F(NotifyTest, MessagesReachTheServiceManager) {
  Notifier n;
  EXPECT_TRUE(n.ready());
  EXPECT_EQ(receive(), "READY=1");
  EXPECT_TRUE(n.status("3 devices\nring live"));
  EXPECT_EQ(receive(), "STATUS=3 devices ring live");
  EXPECT_TRUE(n.reloading());
  EXPECT_EQ(receive(), "RELOADING=1");
  EXPECT_TRUE(n.watchdog());
  EXPECT_EQ(receive(), "WATCHDOG=1");
  EXPECT_TRUE(n.stopping());
  EXPECT_EQ(receive(), "STOPPING=1");
}

TEST_F(NotifyTest, OutsideSystemdEverythingIsANoOp) {
  ::unsetenv("NOTIFY_SOCKET");
  Notifier n;
  EXPECT_FALSE(n.ready());
  EXPECT_FALSE(n.watchdog());
  EXPECT_FALSE(Notifier::watchdog_interval_ns().has_value());
}

TEST_F(NotifyTest, WatchdogIntervalIsHalfTheTimeoutAndOnlyForUs) {
  ::setenv("WATCHDOG_USEC", "5000000", 1);
  ::setenv("WATCHDOG_PID", std::to_string(::getpid()).c_str(), 1);
  ASSERT_TRUE(Notifier::watchdog_interval_ns().has_value());
  EXPECT_EQ(*Notifier::watchdog_interval_ns(), 2'500'000'000);
  ::setenv("WATCHDOG_PID", std::to_string(::getpid() + 1).c_str(), 1);  // meant for another process
  EXPECT_FALSE(Notifier::watchdog_interval_ns().has_value());
}

TEST_F(NotifyTest, PingerPingsOncePerInterval) {
  WatchdogPinger pinger(1'000'000'000);
  ASSERT_TRUE(pinger.enabled());
  EXPECT_TRUE(pinger.tick(5'000'000'000));
  EXPECT_EQ(receive(), "WATCHDOG=1");
  EXPECT_FALSE(pinger.tick(5'500'000'000));
  EXPECT_FALSE(pinger.tick(5'999'999'999));
  EXPECT_TRUE(pinger.tick(6'000'000'000));
  EXPECT_EQ(receive(), "WATCHDOG=1");
  WatchdogPinger off(std::nullopt);
  EXPECT_FALSE(off.enabled());
  EXPECT_FALSE(off.tick(1'000'000'000'000));
}

}  // namespace
}  // namespace proprio::daemon
