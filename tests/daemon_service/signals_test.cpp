// SIGTERM/SIGINT/SIGHUP arrive as events on the signalfd, not as handlers.
#include <gtest/gtest.h>
#include <pthread.h>

#include <csignal>

#include "proprio/daemon/signals.hpp"

namespace proprio::daemon {
namespace {

TEST(SignalEvents, StopAndReload) {
  SignalEvents events;
  ASSERT_TRUE(events.valid());
  EXPECT_FALSE(events.wait(0).has_value());
  ASSERT_EQ(::raise(SIGHUP), 0);  // blocked, so pending instead of killing the test
  EXPECT_EQ(events.wait(1000), SignalEvent::reload);
  ASSERT_EQ(::raise(SIGTERM), 0);
  EXPECT_EQ(events.wait(1000), SignalEvent::stop);
  ASSERT_EQ(::raise(SIGINT), 0);
  EXPECT_EQ(events.wait(1000), SignalEvent::stop);
  EXPECT_FALSE(events.wait(20).has_value());
}

TEST(SignalEvents, RestoresTheMaskItFound) {
  {
    SignalEvents events;
    sigset_t now;
    pthread_sigmask(SIG_BLOCK, nullptr, &now);
    EXPECT_EQ(sigismember(&now, SIGHUP), 1);
  }
  sigset_t after;
  pthread_sigmask(SIG_BLOCK, nullptr, &after);
  EXPECT_EQ(sigismember(&after, SIGHUP), 0);
  EXPECT_EQ(sigismember(&after, SIGTERM), 0);
}

}  // namespace
}  // namespace proprio::daemon
