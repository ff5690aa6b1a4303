// The start-up profile (ControlHandlers::apply_startup_profile) in-process: it is applied on
// the solver's first tick without asking for a reply, so the first control command after it
// gets its own reply and nothing is left parked in the command channel.
#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

#include "proprio/daemon/commands.hpp"
#include "proprio/daemon/control.hpp"
#include "proprio/daemon/control_handlers.hpp"
#include "proprio/daemon/profile_store.hpp"
#include "proprio/daemon/runtime.hpp"
#include "proprio/ik/body_solver.hpp"
#include "proprio_test/process.hpp"
#include "proprio_test/temp_dir.hpp"

namespace proprio::test {
namespace {

using nlohmann::json;

TEST(StartupProfile, TheFirstCommandAfterItGetsItsOwnReplyAndNoneIsParked) {
  TempDir dir("proprio-startup");
  const std::string profiles = dir.file("profiles");
  const daemon::ProfileStore store(profiles);
  ik::BodyProfile alice;
  alice.manual_height_m = 1.62f;
  alice.manual_wrist_span_m = 1.40f;
  std::string error;
  ASSERT_TRUE(store.save("alice", alice, error)) << error;
  ASSERT_TRUE(store.set_active("alice", error)) << error;

  // The handlers need a runtime for devices and status; this one is never run.
  daemon::RuntimeOptions options;
  options.fake = true;
  options.deterministic = true;
  options.scenario = "idle";
  options.shm.name = "proprio-startup-" + std::to_string(::getpid());
  auto runtime = daemon::Runtime::create(options, error);
  ASSERT_TRUE(runtime) << error;
  daemon::SolverCommands commands;
  daemon::ControlHandlersOptions handler_options;
  handler_options.profile_dir = profiles;
  daemon::ControlHandlers handlers(*runtime, commands, handler_options);
  std::FILE* log = std::tmpfile();
  ASSERT_NE(log, nullptr);
  handlers.apply_startup_profile(log);
  daemon::ControlServer server;
  handlers.register_with(server);

  // The solver thread, as the runtime drives it: the queued commands at the start of each tick.
  std::atomic<bool> stop{false};
  std::thread solver_thread([&] {
    ik::BodySolver solver;
    std::array<daemon::DeviceState, 3> states{};
    const std::array<bool, 3> have{};
    std::int64_t t_ns = 0;
    while (!stop.load()) {
      commands.before_solve(solver, states, have, t_ns += 2'000'000);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  });
  // The first command: a get, answered with the body the start-up profile set.
  const json get = server.handle_line(R"({"cmd":"profile","action":"get"})");
  // A second, different one: its reply is its own too (a recenter without a headset pose).
  const json recenter = server.handle_line(R"({"cmd":"recenter"})");
  const std::size_t parked = commands.channel().parked();
  stop.store(true);
  solver_thread.join();

  EXPECT_EQ(get.value("ok", false), true) << get.dump();
  EXPECT_EQ(get.value("profile", ""), "alice") << get.dump();
  EXPECT_NEAR(get.value("height_m", 0.0), 1.62, 1e-4) << get.dump();
  EXPECT_NEAR(get.value("manual_wrist_span_m", 0.0), 1.40, 1e-4) << get.dump();
  EXPECT_EQ(recenter.value("ok", true), false) << recenter.dump();
  EXPECT_NE(recenter.value("error", "").find("no headset pose yet"), std::string::npos) << recenter.dump();
  EXPECT_EQ(parked, 0u) << "a reply nobody takes was left in the command channel";
  std::rewind(log);
  char line[512] = {};
  ASSERT_NE(std::fgets(line, sizeof line, log), nullptr);
  EXPECT_NE(std::string(line).find("propriod: applying profile 'alice'"), std::string::npos) << line;
  std::fclose(log);
}

}  // namespace
}  // namespace proprio::test
