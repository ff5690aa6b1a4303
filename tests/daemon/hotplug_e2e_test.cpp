// Hotplug through the whole daemon: `propriod --fake` in its own process, its fake devices
// unplugged and replugged over the control socket ({"cmd":"fake",...}), which goes through
// the same hotplug manager, reader threads and solver as real hidraw devices. This process
// reads the ring through libproprio_shm the whole time and checks what a renderer would see.
// The two timing requirements (an unplug marked in the ring within 100 ms, a replug
// re-opened within 1 s) are measured from just before the request is sent to the writer's
// stamp on the first frame, in ring order, that shows the change: this process's own
// scheduling can only lengthen the interval, never hide a slow daemon.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "proprio/daemon/control.hpp"
#include "proprio/drivers/hotplug.hpp"
#include "proprio/shm.h"
#include "proprio_test/process.hpp"
#include "proprio_test/ring.hpp"
#include "proprio_test/temp_dir.hpp"

namespace {

using proprio::test::next_frame_where;
using proprio::test::now_ns;
using proprio::test::read_file;
using proprio::test::skip_to_newest;
using proprio::test::wait_until;

// A propriod child with fake devices, its own ring, control socket and log.
class Daemon {
 public:
  explicit Daemon(const std::string& tag, std::vector<std::string> extra = {}) : dir("proprio-hotplug") {
    shm = "proprio-hotplug-" + tag + "-" + std::to_string(::getpid());
    socket = dir.file("control");
    log = dir.file("propriod.log");
    std::vector<std::string> args{"--fake=idle", "--shm", shm, "--control-socket", socket};
    args.insert(args.end(), extra.begin(), extra.end());
    pid = proprio::test::spawn_propriod(std::move(args), log);
  }
  ~Daemon() {
    if (reader) proprio_shm_close(reader);
    if (pid > 0) proprio::test::stop_process(pid);
    ::shm_unlink(("/" + shm + ".lock").c_str());
  }

  bool open(double seconds) {
    reader = proprio::test::open_ring(shm, seconds);
    return reader != nullptr;
  }

  nlohmann::json call(const nlohmann::json& request) {
    std::string error;
    auto reply = proprio::daemon::control_call(socket, request, 5000, error);
    if (!reply) return {{"ok", false}, {"error", error}};
    return *reply;
  }

  nlohmann::json plug(const std::string& device, bool plugged) {
    return call({{"cmd", "fake"}, {"action", plugged ? "replug" : "unplug"}, {"device", device}});
  }

  // The devices whose reader streams, from the status command.
  int running() { return call({{"cmd", "status"}}).value("devices_running", -1); }

  proprio::test::TempDir dir;
  std::string shm, socket, log;
  pid_t pid = -1;
  proprio_shm_reader* reader = nullptr;
};

// Polls the ring until `pred` holds for the newest frame; returns that frame's publish time
// (0 on timeout).
std::int64_t wait_for(proprio_shm_reader* r, const std::function<bool(const proprio_shm_frame&)>& pred,
                      double seconds, proprio_shm_frame* out = nullptr) {
  proprio_shm_frame f{};
  const bool held = wait_until([&] { return proprio_shm_read_latest(r, &f) == PROPRIO_SHM_OK && pred(f); }, seconds, 1);
  if (!held) return 0;
  if (out) *out = f;
  return static_cast<std::int64_t>(f.publish_time_ns);
}

bool connected(const proprio_shm_frame& f, int slot) {
  return (f.devices[slot].status & PROPRIO_SHM_DEV_CONNECTED) != 0;
}

// A second reader in this process that reads the newest frame every millisecond and
// counts anything a renderer would call a failure.
class Watcher {
 public:
  explicit Watcher(const std::string& shm) {
    EXPECT_EQ(proprio_shm_open(shm.c_str(), &reader_, nullptr, 0), PROPRIO_SHM_OK);
    generation_ = proprio_shm_generation(reader_);
    thread_ = std::thread([this] {
      proprio_shm_frame f{};
      while (!stop_) {
        const proprio_shm_status st = proprio_shm_read_latest(reader_, &f);
        if (st != PROPRIO_SHM_OK) {
          ++errors_;
        } else {
          if (f.frame_number < last_) ++backwards_;
          last_ = f.frame_number;
          ++reads_;
        }
        if (proprio_shm_generation(reader_) != generation_) ++generation_changes_;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    });
  }
  ~Watcher() {
    stop_ = true;
    thread_.join();
    proprio_shm_close(reader_);
  }
  std::uint64_t last() const { return last_; }
  std::atomic<std::uint64_t> errors_{0}, backwards_{0}, reads_{0}, generation_changes_{0};

 private:
  proprio_shm_reader* reader_ = nullptr;
  std::uint64_t generation_ = 0;
  std::atomic<std::uint64_t> last_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

TEST(HotplugE2E, UnpluggedControllerIsMarkedWithin100msAndReopenedWithin1s) {
  Daemon d("replug");
  ASSERT_TRUE(d.open(20.0)) << read_file(d.log);
  // Wait until every device streams (the head and both hands connected and tracked).
  ASSERT_GT(wait_for(d.reader, [](const proprio_shm_frame& f) {
              return connected(f, 0) && connected(f, 1) && connected(f, 2) &&
                     (f.devices[1].status & PROPRIO_SHM_DEV_POSITION_TRACKED);
            }, 20.0), 0) << read_file(d.log);
  Watcher watcher(d.shm);
  ASSERT_TRUE(wait_until([&] { return watcher.reads_.load() > 0; }, 20.0)) << "the watcher never read a frame";
  const std::uint64_t before = watcher.last();

  // The requirement: from the unplug (no earlier than this stamp) to the first frame that
  // says so, by the writer's clock.
  skip_to_newest(d.reader);
  const std::int64_t t_unplug = now_ns();
  ASSERT_TRUE(d.plug("left", false).value("ok", false));
  proprio_shm_frame lost{};
  ASSERT_TRUE(next_frame_where(d.reader, [](const proprio_shm_frame& f) { return !connected(f, 1); }, 5.0, lost))
      << "the unplugged controller never showed as disconnected\n" << read_file(d.log);
  const std::int64_t t_marked = static_cast<std::int64_t>(lost.publish_time_ns);
  EXPECT_LT(t_marked - t_unplug, 100'000'000) << "marked after " << (t_marked - t_unplug) / 1000 << " us";

  // Degraded, not dropped: the lost hand comes from the arm model and the frame says so.
  // Checked on a frame where the right controller's newest sample is fresh: on a loaded
  // machine a frame can find it stale for a moment, and then it is rightly degraded too
  // (a CI run saw that once); what must hold is that the unplug itself leaves it alone.
  proprio_shm_frame degraded{};
  ASSERT_GT(wait_for(d.reader, [](const proprio_shm_frame& f) {
              return !connected(f, 1) && (f.devices[2].status & PROPRIO_SHM_DEV_POSITION_TRACKED);
            }, 5.0, &degraded), 0) << "no frame with the left hand unplugged and the right one tracked";
  EXPECT_TRUE(degraded.frame_flags & PROPRIO_SHM_FRAME_LEFT_DEGRADED);
  EXPECT_FALSE(degraded.frame_flags & PROPRIO_SHM_FRAME_RIGHT_DEGRADED);
  EXPECT_TRUE(degraded.devices[1].status & PROPRIO_SHM_DEV_POSITION_INFERRED);
  EXPECT_FALSE(degraded.devices[1].status & PROPRIO_SHM_DEV_POSITION_TRACKED);
  EXPECT_TRUE(connected(degraded, 0) && connected(degraded, 2)) << "the other devices keep streaming";
  // The arm model puts the hand below the shoulder, near the head, not at the origin.
  const float* hand = degraded.joints[9].position_m;  // leftHand
  const float* head = degraded.joints[5].position_m;
  EXPECT_LT(hand[1], head[1]);
  EXPECT_GT(hand[1], 0.5f);
  EXPECT_LT(std::abs(hand[0] - head[0]) + std::abs(hand[2] - head[2]), 1.0f);

  // The unplug is complete (its reader let go) before the replug, so the replug is a new open.
  ASSERT_TRUE(wait_until([&] { return d.running() == 2; }, 20.0, 10)) << read_file(d.log);
  skip_to_newest(d.reader);
  const std::int64_t t_replug = now_ns();
  ASSERT_TRUE(d.plug("left", true).value("ok", false));
  proprio_shm_frame again{};
  ASSERT_TRUE(next_frame_where(d.reader, [](const proprio_shm_frame& f) { return connected(f, 1); }, 5.0, again))
      << "the replugged controller never came back\n" << read_file(d.log);
  const std::int64_t t_back = static_cast<std::int64_t>(again.publish_time_ns);
  EXPECT_LT(t_back - t_replug, 1'000'000'000) << "reopened after " << (t_back - t_replug) / 1'000'000 << " ms";
  std::printf("hotplug: unplug visible in the ring after %.2f ms, replug after %.1f ms\n",
              static_cast<double>(t_marked - t_unplug) * 1e-6, static_cast<double>(t_back - t_replug) * 1e-6);
  proprio_shm_frame back{};
  ASSERT_GT(wait_for(d.reader, [](const proprio_shm_frame& f) {
              return connected(f, 1) && (f.devices[1].status & PROPRIO_SHM_DEV_ORIENTATION_TRACKED) &&
                     !(f.frame_flags & PROPRIO_SHM_FRAME_LEFT_DEGRADED);
            }, 5.0, &back), 0) << "the replugged controller streams and is tracked again";

  // Frames kept coming throughout, in order, from the same writer.
  EXPECT_TRUE(wait_until([&] { return watcher.last() > back.frame_number; }, 20.0)) << "frames stopped";
  EXPECT_GT(watcher.last(), before);
  EXPECT_EQ(watcher.errors_.load(), 0u);
  EXPECT_EQ(watcher.backwards_.load(), 0u);
  EXPECT_EQ(watcher.generation_changes_.load(), 0u) << "a hotplug must not restart the writer";
  EXPECT_EQ(proprio_shm_check_writer(d.reader, 0, 5'000'000'000), PROPRIO_SHM_OK);

  // proprio devices sees the slot's history: two starts, running again.
  const nlohmann::json status = d.call({{"cmd", "status"}});
  EXPECT_TRUE(status.value("ok", false)) << status.dump();
  EXPECT_EQ(status.value("devices_running", 0), 3) << status.dump();
}

TEST(HotplugE2E, FlappingDeviceIsHeldBackThenRecovers) {
  Daemon d("flap");
  ASSERT_TRUE(d.open(20.0)) << read_file(d.log);
  ASSERT_GT(wait_for(d.reader, [](const proprio_shm_frame& f) { return connected(f, 2); }, 20.0), 0);
  Watcher watcher(d.shm);
  // Three unplugs inside the flap window (3 in 10 s): the third re-add is held for
  // flap_hold_ns from the re-add, which the daemon handles after our request.
  const std::int64_t hold_ns = proprio::drivers::HotplugOptions{}.flap_hold_ns;
  std::int64_t t_last_replug = 0;
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(d.plug("right", false).value("ok", false));
    ASSERT_GT(wait_for(d.reader, [](const proprio_shm_frame& f) { return !connected(f, 2); }, 5.0), 0);
    ASSERT_TRUE(wait_until([&] { return d.running() == 2; }, 20.0, 10)) << read_file(d.log);
    skip_to_newest(d.reader);
    t_last_replug = now_ns();
    ASSERT_TRUE(d.plug("right", true).value("ok", false));
    if (i < 2) {
      ASSERT_GT(wait_for(d.reader, [](const proprio_shm_frame& f) { return connected(f, 2); }, 5.0), 0);
    }
  }
  // Held back: every frame until it recovers shows the hand from the arm model...
  std::uint64_t held_frames = 0;
  bool held_flags_ok = true;
  proprio_shm_frame back{};
  ASSERT_TRUE(next_frame_where(d.reader, [&](const proprio_shm_frame& f) {
    if (connected(f, 2)) return true;
    ++held_frames;
    held_flags_ok = held_flags_ok && (f.frame_flags & PROPRIO_SHM_FRAME_RIGHT_DEGRADED) &&
                    (f.devices[2].status & PROPRIO_SHM_DEV_POSITION_INFERRED);
    return false;
  }, 20.0 + 1e-9 * static_cast<double>(hold_ns), back)) << "the flapping device never recovered\n" << read_file(d.log);
  EXPECT_GT(held_frames, 0u);
  EXPECT_TRUE(held_flags_ok) << "a held-back device is degraded and inferred in every frame";
  // ...and it comes back only after the hold: a lower bound, which load can only lengthen.
  EXPECT_GE(static_cast<std::int64_t>(back.publish_time_ns) - t_last_replug, hold_ns)
      << "a flapping device must be held back before it is opened again";
  EXPECT_NE(read_file(d.log).find("is flapping"), std::string::npos) << read_file(d.log);
  EXPECT_TRUE(wait_until([&] { return watcher.reads_.load() > 1000; }, 30.0)) << "the watcher kept reading";
  EXPECT_EQ(watcher.errors_.load(), 0u);
  EXPECT_EQ(watcher.generation_changes_.load(), 0u);
}

TEST(HotplugE2E, UnknownFakeDeviceOrActionIsRefusedInOneLine) {
  Daemon d("refuse");
  ASSERT_TRUE(d.open(20.0)) << read_file(d.log);
  const nlohmann::json bad_device = d.plug("tail", false);
  EXPECT_FALSE(bad_device.value("ok", true));
  EXPECT_NE(bad_device.value("error", "").find("head, left, right"), std::string::npos) << bad_device.dump();
  const nlohmann::json bad_action = d.call({{"cmd", "fake"}, {"action", "shake"}, {"device", "left"}});
  EXPECT_FALSE(bad_action.value("ok", true));
  EXPECT_NE(bad_action.value("error", "").find("unplug"), std::string::npos) << bad_action.dump();
}

}  // namespace
