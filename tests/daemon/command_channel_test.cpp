// The control-to-solver command channel (commands.hpp): a control-side call sleeps until its
// own reply arrives (no polling), a reply that comes after the caller gave up is dropped
// instead of parked, a recording's pending reply survives other calls, the start-up profile
// asks for no reply at all, and the solver side never blocks, even when nobody reads.
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <array>
#include <atomic>
#include <chrono>
#include <thread>

#include "proprio/daemon/commands.hpp"
#include "proprio/ik/body_solver.hpp"
#include "proprio_test/process.hpp"

namespace {

using namespace proprio::daemon;

// Voluntary context switches of the calling thread so far: a thread that sleeps on a futex
// until woken adds one or two; one that polls adds one per poll.
long voluntary_switches() {
  rusage u{};
  getrusage(RUSAGE_THREAD, &u);
  return u.ru_nvcsw;
}

// A stand-in solver thread: answers each command after `delay`, echoing its id and type.
class SlowSolver {
 public:
  SlowSolver(CommandChannel& channel, std::chrono::milliseconds delay) : channel_(channel) {
    thread_ = std::thread([this, delay] {
      Command c;
      while (!stop_.load()) {
        if (!channel_.pop(c)) {
          std::this_thread::sleep_for(std::chrono::milliseconds(1));  // the solver's tick
          continue;
        }
        std::this_thread::sleep_for(delay);
        CommandReply r;
        r.id = c.id;
        r.type = c.type;
        r.ok = true;
        ++answered_;  // before the reply: a caller that has its reply sees the count
        channel_.reply(r);
      }
    });
  }
  ~SlowSolver() {
    stop_.store(true);
    thread_.join();
  }
  [[nodiscard]] int answered() const { return answered_.load(); }

 private:
  CommandChannel& channel_;
  std::atomic<bool> stop_{false};
  std::atomic<int> answered_{0};
  std::thread thread_;
};

TEST(CommandChannel, CallSleepsUntilItsReplyArrivesInsteadOfPolling) {
  CommandChannel channel;
  SlowSolver solver(channel, std::chrono::milliseconds(300));
  Command c;
  c.type = CommandType::recenter;
  const long switches_before = voluntary_switches();
  const auto reply = channel.call(c, 60'000);
  const long switches = voluntary_switches() - switches_before;
  ASSERT_TRUE(reply.has_value());
  EXPECT_EQ(reply->type, CommandType::recenter);
  EXPECT_TRUE(reply->ok);
  // Polling every millisecond for the 300 ms the solver takes would be hundreds of switches.
  EXPECT_LE(switches, 10) << "the caller woke " << switches << " times while it waited";
  EXPECT_EQ(channel.parked(), 0u);
}

TEST(CommandChannel, ALateReplyIsDroppedAndTheNextCallGetsItsOwn) {
  CommandChannel channel;
  Command get;
  get.type = CommandType::get_profile;
  EXPECT_FALSE(channel.call(get, 50).has_value()) << "no solver: the call times out";
  {
    // The solver wakes up late and answers the abandoned call, then the next one.
    SlowSolver solver(channel, std::chrono::milliseconds(0));
    Command recenter;
    recenter.type = CommandType::recenter;
    const auto reply = channel.call(recenter, 60'000);
    ASSERT_TRUE(reply.has_value());
    EXPECT_EQ(reply->type, CommandType::recenter) << "the abandoned call's reply went to the next caller";
    EXPECT_EQ(solver.answered(), 2);
  }
  EXPECT_EQ(channel.parked(), 0u) << "the late reply is dropped, not kept for ever";
}

TEST(CommandChannel, APendingReplyWaitsForItsOwnerWhileOtherCallsRun) {
  CommandChannel channel;
  SlowSolver solver(channel, std::chrono::milliseconds(0));
  Command attach;
  attach.type = CommandType::attach_recorder;
  const auto attach_id = channel.submit(attach);  // a recording polls for this one later
  ASSERT_TRUE(attach_id.has_value());
  ASSERT_TRUE(proprio::test::wait_until([&] { return solver.answered() == 1; }, 20.0));
  Command get;
  get.type = CommandType::get_profile;
  const auto reply = channel.call(get, 60'000);
  ASSERT_TRUE(reply.has_value());
  EXPECT_EQ(reply->type, CommandType::get_profile);
  const auto attached = channel.take(*attach_id);
  ASSERT_TRUE(attached.has_value()) << "the recording's reply was lost to another call";
  EXPECT_EQ(attached->type, CommandType::attach_recorder);
  EXPECT_FALSE(channel.take(*attach_id).has_value()) << "a reply is taken once";
  EXPECT_EQ(channel.parked(), 0u);
}

TEST(CommandChannel, TheSolverSideNeverBlocksWhenNobodyReads) {
  CommandChannel channel;
  CommandReply r;
  r.ok = true;
  for (std::uint32_t i = 1; i <= 64; ++i) {  // four times the queue: the surplus is dropped
    r.id = i;
    channel.reply(r);
  }
  EXPECT_EQ(channel.parked(), 16u) << "the reply queue holds 16";
}

// The solver thread as the runtime runs it: SolverCommands::before_solve once per tick.
class SolverLoop {
 public:
  explicit SolverLoop(SolverCommands& commands) {
    thread_ = std::thread([this, &commands] {
      proprio::ik::BodySolver solver;
      std::array<DeviceState, 3> states{};
      const std::array<bool, 3> have{};
      std::int64_t t_ns = 0;
      while (!stop_.load()) {
        commands.before_solve(solver, states, have, t_ns += 2'000'000);
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
    });
  }
  ~SolverLoop() {
    stop_.store(true);
    thread_.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

TEST(SolverCommands, AProfileSentWithoutAReplyIsAppliedAndLeavesNothingBehind) {
  SolverCommands commands;
  Command startup;  // what ControlHandlers::apply_startup_profile queues before the first tick
  startup.type = CommandType::set_profile;
  startup.profile.manual_height_m = 1.62f;
  startup.wants_reply = false;
  ASSERT_TRUE(commands.channel().submit(startup).has_value());
  SolverLoop loop(commands);
  Command get;
  get.type = CommandType::get_profile;
  const auto reply = commands.channel().call(get, 60'000);
  ASSERT_TRUE(reply.has_value());
  EXPECT_EQ(reply->type, CommandType::get_profile) << "the first call got its own reply";
  EXPECT_FLOAT_EQ(reply->profile.manual_height_m, 1.62f) << "the start-up profile was applied first";
  EXPECT_EQ(commands.channel().parked(), 0u) << "no reply was sent for the start-up profile";
}

}  // namespace
