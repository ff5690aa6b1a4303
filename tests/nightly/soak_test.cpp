// Soak: propriod with three fake devices at 1 kHz (Index HMD, two Index controllers) for
// 10 minutes (PROPRIO_SOAK_SECONDS to shorten), a reader taking every frame in order the
// whole time. Memory must not grow after the warm-up, frames must be continuous (every
// frame number once, in order, nothing lost), devices must never drop and the writer never
// restart or stall.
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

namespace {

std::int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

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
  const std::string socket = "/tmp/proprio-soak-" + tag + ".sock";
  const std::string log = "/tmp/proprio-soak-" + tag + ".log";
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 2);
    const std::string bin = std::string(PROPRIO_BIN_DIR) + "/propriod";
    ::execl(bin.c_str(), bin.c_str(), "--fake=demo", "--left-index", "--fake-controller-rate", "1000", "--shm",
            shm.c_str(), "--control-socket", socket.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  proprio_shm_reader* r = nullptr;
  const std::int64_t open_deadline = now_ns() + 20'000'000'000;
  while (now_ns() < open_deadline && proprio_shm_open(shm.c_str(), &r, nullptr, 0) != PROPRIO_SHM_OK) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_NE(r, nullptr) << "propriod never created its ring";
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
      if (proprio_shm_check_writer(r, now, 250'000'000) != PROPRIO_SHM_OK) ++stale;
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
  EXPECT_GT(static_cast<double>(frames), 0.9 * 500.0 * seconds);
  EXPECT_EQ(lost, 0u) << "the reader fell more than a ring behind";
  EXPECT_EQ(gaps, 0u);
  EXPECT_EQ(errors, 0u);
  EXPECT_EQ(dropped, 0u) << "a device dropped out during the soak";
  EXPECT_EQ(stale, 0u);
  EXPECT_EQ(proprio_shm_generation(r), generation);
  proprio_shm_close(r);
  ::unlink(log.c_str());
  ::shm_unlink(("/" + shm + ".lock").c_str());
}

}  // namespace
