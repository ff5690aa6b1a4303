// A propriod with no device (a workstation whose headset is unplugged) must sleep, not poll:
// its reader threads wait for an offer and its solver ticks only as fast as the ring's
// heartbeat promise (>= 10 Hz) needs. Counted in context switches, which a loaded machine
// does not inflate (it adds involuntary ones, not voluntary sleeps).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "proprio/shm.h"
#include "proprio_test/process.hpp"
#include "proprio_test/ring.hpp"
#include "proprio_test/temp_dir.hpp"

namespace {

using proprio::test::read_file;

// Voluntary context switches of every thread of `pid` (each one a sleep that ended).
long voluntary_switches(pid_t pid) {
  long total = 0;
  for (const auto& task : std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/task")) {
    std::ifstream status(task.path() / "status");
    std::string key;
    long value = 0;
    while (status >> key) {
      if (key == "voluntary_ctxt_switches:" && status >> value) total += value;
    }
  }
  return total;
}

TEST(Idle, WithoutDevicesThePropriodSleepsAndStillBeats) {
  const proprio::test::TempDir dir("proprio-idle");
  const std::string shm = "proprio-idle-" + std::to_string(::getpid());
  const std::string log = dir.file("propriod.log");
  const std::string config =
      dir.write("propriod.toml", "[devices]\nuse = [\"serial:nothing-matches-this\"]\n\n[shm]\nname = \"" + shm + "\"\n");
  const pid_t pid = proprio::test::spawn_propriod({"--config", config, "--control-socket", dir.file("control")}, log, {});
  proprio_shm_reader* r = proprio::test::open_ring(shm, 20.0, false);
  ASSERT_NE(r, nullptr) << read_file(log);

  // 2 s of waiting for a headset. Polling readers (3 x 200/s) and a 500 Hz solver were
  // 2 250 wake-ups here; sleeping ones are ~110 (solver 20/s, hotplug retries 20/s, the rest).
  const long before = voluntary_switches(pid);
  int beats_ok = 0;
  for (int i = 0; i < 20; ++i) {
    ::usleep(100'000);
    // The reader's default liveness limit (250 ms) holds throughout.
    if (proprio_shm_check_writer(r, 0, 0) == PROPRIO_SHM_OK) ++beats_ok;
  }
  const long woke = voluntary_switches(pid) - before;
  EXPECT_LT(woke, 400) << "an idle propriod woke " << woke << " times in 2 s";
  EXPECT_EQ(beats_ok, 20) << "the heartbeat went stale while idle: " << proprio_shm_last_error(r);

  ::kill(pid, SIGTERM);
  int wstatus = 0;
  ::waitpid(pid, &wstatus, 0);
  EXPECT_TRUE(WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 0) << read_file(log);
  proprio_shm_close(r);
  ::shm_unlink(("/" + shm + ".lock").c_str());
}

}  // namespace
