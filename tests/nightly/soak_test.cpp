// Soak: propriod with three fake devices at 1 kHz (Index HMD, two Index controllers) for
// 10 minutes (PROPRIO_SOAK_SECONDS to shorten), a reader taking every frame in order the
// whole time. Memory must not grow after the warm-up, frames must be continuous (every
// frame number once, in order, nothing lost), devices must never drop and the writer never
// restart or stop (its heartbeat never seconds old). How fast it publishes is bench/'s
// business: here the header's rate and a generous floor only.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <thread>

#include "proprio/daemon/control.hpp"
#include "proprio/shm.h"
#include "proprio_test/process.hpp"
#include "proprio_test/ring.hpp"
#include "proprio_test/temp_dir.hpp"

namespace {

using proprio::test::now_ns;

long status_kib(pid_t pid, const char* key) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind(key, 0) == 0) return std::atol(line.c_str() + std::strlen(key) + 1);
  }
  return -1;
}

TEST(Soak, ThreeDevicesAt1kHzRunWithoutMemoryGrowthOrGaps) {
  const char* env = std::getenv("PROPRIO_SOAK_SECONDS");
  const double seconds = env ? std::atof(env) : 600.0;
  ASSERT_GT(seconds, 20.0) << "PROPRIO_SOAK_SECONDS must leave room for the 15 s warm-up";
  const double warmup_s = 15.0;
  const std::string tag = std::to_string(::getpid());
  const std::string shm = "proprio-soak-" + tag;
  const proprio::test::TempDir dir("proprio-soak");
  const std::string socket = dir.file("control");
  const std::string log = dir.file("propriod.log");
  const pid_t pid = proprio::test::spawn_propriod({"--fake=demo", "--left-index", "--fake-controller-rate", "1000",
                                                   "--shm", shm, "--control-socket", socket}, log);
  // Wait for a first frame: a ring just created is still STARTING, which a liveness check
  // would rightly count as a stall (it did, once, in a 10-minute run).
  proprio_shm_reader* r = proprio::test::open_ring(shm, 20.0, true);
  ASSERT_NE(r, nullptr) << "propriod never created its ring";
  EXPECT_EQ(proprio::test::publish_rate_hz(r), 500u);
  const std::uint64_t generation = proprio_shm_generation(r);

  const std::int64_t t0 = now_ns();
  const std::int64_t warm_end = t0 + static_cast<std::int64_t>(warmup_s * 1e9);
  const std::int64_t end = t0 + static_cast<std::int64_t>(seconds * 1e9);
  long rss_warm = -1;
  std::uint64_t frames = 0, lost = 0, gaps = 0, errors = 0, dropped = 0, stale = 0;
  std::uint64_t expected = 0;
  bool first = true;
  std::int64_t next_check = t0;
  proprio_shm_frame f{};
  while (now_ns() < end) {
    std::uint64_t skipped = 0;
    const proprio_shm_status st = proprio_shm_read_next(r, &f, &skipped);
    if (st == PROPRIO_SHM_NO_FRAME) {
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    } else if (st != PROPRIO_SHM_OK) {
      ++errors;
    } else {
      lost += skipped;
      if (!first && f.frame_number != expected) ++gaps;
      first = false;
      expected = f.frame_number + 1;
      ++frames;
      // After the first second every device streams; none may drop for the rest of the run.
      if (now_ns() > t0 + 3'000'000'000) {
        for (int d = 0; d < 3; ++d) {
          if (!(f.devices[d].status & PROPRIO_SHM_DEV_CONNECTED)) ++dropped;
        }
      }
    }
    const std::int64_t now = now_ns();
    if (now >= next_check) {
      next_check = now + 1'000'000'000;
      if (proprio_shm_check_writer(r, now, 5'000'000'000) != PROPRIO_SHM_OK) {
        ++stale;
        std::fprintf(stderr, "soak: stale check at %.1f s: %s\n", static_cast<double>(now - t0) * 1e-9,
                     proprio_shm_last_error(r));
      }
      if (rss_warm < 0 && now >= warm_end) rss_warm = status_kib(pid, "VmRSS:");
    }
  }
  const long rss_end = status_kib(pid, "VmRSS:");
  const long hwm_end = status_kib(pid, "VmHWM:");
  std::string error;
  const auto status = proprio::daemon::control_call(socket, {{"cmd", "status"}}, 2000, error);
  ::kill(pid, SIGTERM);
  int wstatus = 0;
  ::waitpid(pid, &wstatus, 0);

  std::printf("soak: %.0f s, %llu frames read in order (%.1f Hz), lost %llu, gaps %llu, read errors %llu, "
              "device drops %llu, stale checks %llu\n",
              seconds, static_cast<unsigned long long>(frames), static_cast<double>(frames) / seconds,
              static_cast<unsigned long long>(lost), static_cast<unsigned long long>(gaps),
              static_cast<unsigned long long>(errors), static_cast<unsigned long long>(dropped),
              static_cast<unsigned long long>(stale));
  std::printf("soak: VmRSS %ld KiB after %.0f s warm-up, %ld KiB at the end (growth %ld KiB), VmHWM %ld KiB\n",
              rss_warm, warmup_s, rss_end, rss_end - rss_warm, hwm_end);
  if (status) {
    std::printf("soak: latency p50 %.1f us, p99 %.1f us over %llu frames\n", status->value("latency_p50_us", 0.0),
                status->value("latency_p99_us", 0.0),
                static_cast<unsigned long long>(status->value("latency_frames", 0ull)));
  }
  ASSERT_TRUE(status.has_value()) << error;
  EXPECT_EQ(status->value("devices_running", 0), 3);
  EXPECT_TRUE(WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 0);
  ASSERT_GT(rss_warm, 0);
  EXPECT_LE(rss_end - rss_warm, 256) << "resident memory grew after the warm-up";
  EXPECT_LT(hwm_end, 16 * 1024) << "RSS target 16 MiB";
  EXPECT_GT(static_cast<double>(frames), 0.2 * 500.0 * seconds) << "frames came only now and then";
  EXPECT_EQ(lost, 0u) << "the reader fell more than a ring behind";
  EXPECT_EQ(gaps, 0u);
  EXPECT_EQ(errors, 0u);
  EXPECT_EQ(dropped, 0u) << "a device dropped out during the soak";
  EXPECT_EQ(stale, 0u);
  EXPECT_EQ(proprio_shm_generation(r), generation);
  proprio_shm_close(r);
  ::shm_unlink(("/" + shm + ".lock").c_str());
}

}  // namespace
