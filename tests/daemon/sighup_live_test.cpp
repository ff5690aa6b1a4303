// SIGHUP applies the solver rate and the [devices] filter while running: the ring stays (same
// generation), the header advertises the new rate_hz and the frames follow its grid, a device
// the new filter excludes is closed (degraded in the frame) and comes back when the filter
// lets it in again.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <functional>
#include <string>

#include "proprio/shm.h"
#include "proprio_test/process.hpp"
#include "proprio_test/ring.hpp"
#include "proprio_test/temp_dir.hpp"

namespace {

using proprio::test::read_file;
using proprio::test::wait_until;
using proprio::test::write_file;

bool wait_for(proprio_shm_reader* r, const std::function<bool(const proprio_shm_frame&)>& pred, double seconds) {
  proprio_shm_frame f{};
  return wait_until([&] { return proprio_shm_read_latest(r, &f) == PROPRIO_SHM_OK && pred(f); }, seconds, 1);
}

// A second of frames on the grid of `rate_hz`: in order, never more than the grid allows,
// and not a trickle either (the floor is generous: speed is bench/'s business).
void expect_on_grid(proprio_shm_reader* r, double rate_hz) {
  const proprio::test::FrameTrace trace = proprio::test::trace_frames(r, 1.0);
  ASSERT_GE(trace.span_s(), 1.0) << "less than a second of frames";
  EXPECT_TRUE(trace.in_order());
  EXPECT_LE(trace.published(), proprio::test::grid_max_frames(rate_hz, trace.span_s()))
      << trace.published() << " frames in " << trace.span_s() << " s on a " << rate_hz << " Hz grid";
  EXPECT_GE(static_cast<double>(trace.published()), 0.2 * rate_hz * trace.span_s())
      << trace.published() << " frames in " << trace.span_s() << " s on a " << rate_hz << " Hz grid";
}

bool left_connected(const proprio_shm_frame& f) {
  return (f.devices[PROPRIO_SHM_DEVICE_LEFT].status & PROPRIO_SHM_DEV_CONNECTED) != 0;
}

TEST(SighupLive, NewRateAndDeviceFilterApplyWithoutRestartingTheRing) {
  proprio::test::TempDir tmp("proprio-hup-live");
  const std::string dir = tmp.path();
  const std::string shm = "proprio-hup-live-" + std::to_string(::getpid());
  const std::string cfg = dir + "/propriod.toml";
  const std::string base = "[fake]\nenabled = true\nscenario = \"idle\"\nseed = 7\n\n[shm]\nname = \"" + shm +
                           "\"\n\n[paths]\nstate_dir = \"" + dir + "/state\"\n\n";
  write_file(cfg, base + "[solver]\nrate_hz = 200\n");
  const pid_t pid = proprio::test::spawn_propriod({"--config", cfg, "--control-socket", dir + "/ctl"}, dir + "/log");
  proprio_shm_reader* r = proprio::test::open_ring(shm, 20.0, false);
  ASSERT_NE(r, nullptr) << read_file(dir + "/log");
  ASSERT_TRUE(wait_for(r, left_connected, 20.0)) << read_file(dir + "/log");
  const std::uint64_t generation = proprio_shm_generation(r);
  EXPECT_EQ(proprio::test::publish_rate_hz(r), 200u);
  expect_on_grid(r, 200.0);

  // The fake PS Move's serial for seed 7 (fake_rig.cpp): excluded, and a slower solver.
  write_file(cfg, base + "[solver]\nrate_hz = 100\n\n[devices]\nignore = [\"serial:fa:ce:00:00:00:7\"]\n");
  ::kill(pid, SIGHUP);
  EXPECT_TRUE(wait_for(r, [](const proprio_shm_frame& f) {
    return !left_connected(f) && (f.frame_flags & PROPRIO_SHM_FRAME_LEFT_DEGRADED);
  }, 20.0)) << read_file(dir + "/log");
  // The solver loop says when its new grid starts; every frame traced after that is on it.
  ASSERT_TRUE(wait_until([&] { return read_file(dir + "/log").find("solver rate now 100 Hz") != std::string::npos; },
                         20.0, 10)) << read_file(dir + "/log");
  EXPECT_EQ(proprio::test::publish_rate_hz(r), 100u) << "the header advertises the new nominal rate";
  expect_on_grid(r, 100.0);

  // Let it in again: it is opened and streams.
  write_file(cfg, base + "[solver]\nrate_hz = 100\n");
  ::kill(pid, SIGHUP);
  EXPECT_TRUE(wait_for(r, left_connected, 20.0)) << read_file(dir + "/log");
  // Connected is set when a reader takes the session; streaming means fused samples arrive.
  proprio_shm_frame reopened{};
  ASSERT_EQ(proprio_shm_read_latest(r, &reopened), PROPRIO_SHM_OK);
  const std::int64_t t0 = reopened.devices[PROPRIO_SHM_DEVICE_LEFT].sample_time_ns;
  EXPECT_TRUE(wait_for(r, [t0](const proprio_shm_frame& f) {
    const auto& d = f.devices[PROPRIO_SHM_DEVICE_LEFT];
    return (d.status & PROPRIO_SHM_DEV_ORIENTATION_TRACKED) && d.sample_time_ns > t0 + 100'000'000;
  }, 20.0)) << "the re-accepted device must stream again\n" << read_file(dir + "/log");
  EXPECT_EQ(proprio_shm_generation(r), generation) << "a reload must not restart the writer";
  EXPECT_EQ(proprio_shm_check_writer(r, 0, 5'000'000'000), PROPRIO_SHM_OK);

  EXPECT_EQ(proprio::test::stop_process(pid), 0);
  const std::string log = read_file(dir + "/log");
  EXPECT_NE(log.find("solver rate now 100 Hz"), std::string::npos) << log;
  EXPECT_NE(log.find("now excluded by [devices]"), std::string::npos) << log;
  proprio_shm_close(r);
  ::shm_unlink(("/" + shm + ".lock").c_str());
}

}  // namespace
