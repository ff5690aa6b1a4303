// The controllers through the real daemon pipeline, in-process: a fake PS Move's Move button,
// encoded in the Move's real 0x01 report and decoded by its parser, teleports the body (arc
// in the ring while held, the world offset moved and TELEPORTED in exactly one frame after
// the release); an Index controller in the left hand gets the Index's hand offset,
// mirrored, chosen from the device the hotplug layer put in that role; and when hotplug puts
// a PS Move in its place, that hand switches to the Move's offset and its button gesture.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <chrono>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include <glm/geometric.hpp>

#include "proprio/daemon/frame_builder.hpp"
#include "proprio/daemon/runtime.hpp"
#include "proprio/drivers/sony/psmove_layout.hpp"
#include "proprio/ik/hand_offset.hpp"
#include "proprio/ik/skeleton.hpp"
#include "proprio/shm.h"

namespace {

using proprio::Pose;
using proprio::daemon::from_shm;
namespace ik = proprio::ik;

struct Seen {
  std::uint32_t loco = 0;
  std::uint32_t arc_count = 0;
  glm::vec3 arc_first{0.0f};
  glm::vec3 arc_last{0.0f};
  Pose world_offset{};
  Pose target{};
  Pose head{};  // headset, play space
  Pose left{};  // left controller, play space
};

Seen seen(const proprio_shm_frame& f) {
  Seen s;
  s.loco = f.locomotion_flags;
  s.arc_count = f.arc_point_count;
  if (f.arc_point_count > 0) {
    const std::uint32_t n = f.arc_point_count - 1;
    s.arc_first = {f.arc_points_m[0][0], f.arc_points_m[0][1], f.arc_points_m[0][2]};
    s.arc_last = {f.arc_points_m[n][0], f.arc_points_m[n][1], f.arc_points_m[n][2]};
  }
  s.world_offset = from_shm(f.world_offset);
  s.target = from_shm(f.teleport_target);
  s.head = from_shm(f.devices[0].pose);
  s.left = from_shm(f.devices[1].pose);
  return s;
}

float distance(const Pose& a, const Pose& b) {
  return glm::length(a.position_m - b.position_m) + glm::length(glm::vec4(a.orientation.x - b.orientation.x,
                                                                          a.orientation.y - b.orientation.y,
                                                                          a.orientation.z - b.orientation.z,
                                                                          a.orientation.w - b.orientation.w));
}

TEST(ControllerE2E, PsMoveButtonDrawsTheArcThenTeleportsOnceOnRelease) {
  constexpr std::int64_t kPressNs = 2'000'000'000;
  constexpr std::int64_t kReleaseNs = 3'000'000'000;
  proprio::daemon::RuntimeOptions o;
  o.fake = true;
  o.deterministic = true;
  o.scenario = "idle";
  o.run_seconds = 4.5;
  o.rate_hz = 200.0;
  o.shm.name = "proprio-tp-" + std::to_string(::getpid());
  o.fake_buttons[1].holds.push_back({kPressNs, kReleaseNs, proprio::drivers::sony::psmove::kButtonMove});
  std::string error;
  auto rt = proprio::daemon::Runtime::create(o, error);
  ASSERT_TRUE(rt) << error;

  proprio_shm_reader* reader = nullptr;
  std::vector<Seen> frames;
  std::uint64_t lost_total = 0;
  const auto drain = [&] {
    proprio_shm_frame f;
    std::uint64_t lost = 0;
    while (reader && proprio_shm_read_next(reader, &f, &lost) == PROPRIO_SHM_OK) {
      frames.push_back(seen(f));
      lost_total += lost;
    }
  };
  proprio::daemon::RuntimeHooks hooks;
  hooks.on_ready = [&] { ASSERT_EQ(proprio_shm_open(o.shm.name.c_str(), &reader, nullptr, 0), PROPRIO_SHM_OK); };
  hooks.on_tick = drain;  // every 50 ticks: the 128-slot ring never laps
  std::atomic<bool> stop{false};
  rt->run(stop, hooks);
  drain();
  ASSERT_NE(reader, nullptr);
  proprio_shm_close(reader);
  EXPECT_EQ(lost_total, 0u);
  ASSERT_GT(frames.size(), 500u);

  std::size_t first_arc = frames.size(), last_arc = 0, teleports = 0, teleport_at = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].loco & PROPRIO_SHM_LOCO_ARC_ACTIVE) {
      first_arc = std::min(first_arc, i);
      last_arc = i;
    }
    if (frames[i].loco & PROPRIO_SHM_LOCO_TELEPORTED) {
      ++teleports;
      teleport_at = i;
    }
  }
  ASSERT_LT(first_arc, frames.size()) << "the Move button never drew an arc";
  // Held for 1 s at 200 Hz: the arc is in about that many frames, all of them in one run.
  EXPECT_NEAR(static_cast<double>(last_arc - first_arc + 1), 200.0, 10.0);
  for (std::size_t i = first_arc; i <= last_arc; ++i) {
    const Seen& s = frames[i];
    ASSERT_TRUE(s.loco & PROPRIO_SHM_LOCO_ARC_ACTIVE) << "frame " << i;
    ASSERT_EQ(s.arc_count, PROPRIO_SHM_ARC_POINTS);
    // Before the jump the virtual world is the play space: the arc leaves the controller
    // and ends on the floor.
    EXPECT_LT(glm::length(s.arc_first - s.left.position_m), 1e-4f) << "frame " << i;
    if (s.loco & PROPRIO_SHM_LOCO_TARGET_VALID) {
      EXPECT_NEAR(s.arc_last.y, 0.0f, 1e-5f);
    }
  }
  // Nothing moved before the release.
  for (std::size_t i = 0; i <= last_arc; ++i) {
    ASSERT_LT(distance(frames[i].world_offset, Pose{}), 1e-6f) << "frame " << i;
  }
  // Exactly one TELEPORTED frame, the one right after the release; from it on the offset
  // puts the head's floor point on the last target and stays.
  ASSERT_TRUE(frames[last_arc].loco & PROPRIO_SHM_LOCO_TARGET_VALID);
  EXPECT_EQ(teleports, 1u);
  ASSERT_EQ(teleport_at, last_arc + 1);
  const Seen& jump = frames[teleport_at];
  const glm::vec3 head_floor{jump.head.position_m.x, 0.0f, jump.head.position_m.z};
  EXPECT_LT(glm::length(jump.world_offset.transform_point(head_floor) - frames[last_arc].target.position_m), 1e-3f);
  EXPECT_GT(glm::length(jump.world_offset.position_m), 0.05f);
  for (std::size_t i = teleport_at; i < frames.size(); ++i) {
    ASSERT_LT(distance(frames[i].world_offset, jump.world_offset), 1e-6f) << "frame " << i;
  }
}

TEST(ControllerE2E, IndexControllerInTheLeftHandGetsTheMirroredIndexOffset) {
  proprio::daemon::RuntimeOptions o;
  o.fake = true;  // real time, through the hotplug layer that assigns the roles
  o.scenario = "idle";
  o.left_psmove = false;
  o.run_seconds = 1.5;
  o.rate_hz = 200.0;
  o.shm.name = "proprio-ix-" + std::to_string(::getpid());
  std::string error;
  auto rt = proprio::daemon::Runtime::create(o, error);
  ASSERT_TRUE(rt) << error;
  std::atomic<bool> stop{false};
  rt->run(stop, {});
  proprio_shm_reader* reader = nullptr;
  ASSERT_EQ(proprio_shm_open(o.shm.name.c_str(), &reader, nullptr, 0), PROPRIO_SHM_OK);
  proprio_shm_frame f;
  ASSERT_EQ(proprio_shm_read_latest(reader, &f), PROPRIO_SHM_OK);
  proprio_shm_close(reader);
  ASSERT_TRUE(f.devices[1].status & PROPRIO_SHM_DEV_POSITION_TRACKED);

  const Pose left_device = from_shm(f.devices[1].pose);
  const glm::vec3 hand = from_shm(f.joints[ik::index(ik::Bone::leftHand)]).position_m;
  const ik::HandOffset index_left = ik::Mirrored(ik::OffsetFor(ik::ControllerModel::valve_index));
  EXPECT_LT(glm::length(hand - ik::WristFromDevice(left_device, index_left)), 2e-3f);
  // Not the solver's default (Touch).
  const ik::HandOffset touch_left = ik::Mirrored(ik::OffsetFor(ik::ControllerModel::oculus_touch));
  EXPECT_GT(glm::length(hand - ik::WristFromDevice(left_device, touch_left)), 0.01f);
}

// Hotplug swaps the model in the left hand: the Index controller there is pulled out and the
// rig's spare, a PS Move, plugged in; it takes the free left role. The hand must change to
// the Move's offset (mirrored) and to the Move's teleport binding: its Move button, held the
// whole run, draws the arc only once the Move is bound (the Index's stick binding never
// looks at buttons, and the Index in the left hand cannot teleport at all: its parser fills
// no input). Either part left on the Index fails this test.
TEST(ControllerE2E, HotplugSwapToAnotherModelSwitchesTheHandsOffsetAndBinding) {
  proprio::daemon::RuntimeOptions o;
  o.fake = true;  // real time, through the hotplug layer
  o.scenario = "idle";
  o.left_psmove = false;     // an Index controller in the left hand...
  o.fake_spare_left = true;  // ...and a PS Move beside it, unplugged
  o.rate_hz = 200.0;
  o.shm.name = "proprio-swap-" + std::to_string(::getpid());
  o.fake_buttons[1].holds.push_back({0, 3'600'000'000'000, proprio::drivers::sony::psmove::kButtonMove});
  std::string error;
  auto rt = proprio::daemon::Runtime::create(o, error);
  ASSERT_TRUE(rt) << error;
  std::atomic<bool> ready{false}, stop{false};
  proprio::daemon::RuntimeHooks hooks;
  hooks.on_ready = [&] { ready = true; };
  std::thread loop([&] { rt->run(stop, hooks); });
  struct Joiner {
    std::atomic<bool>& stop;
    std::thread& t;
    ~Joiner() {
      stop = true;
      t.join();
    }
  } joiner{stop, loop};

  const auto wait = [](const std::function<bool()>& pred, double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      if (pred()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  };
  ASSERT_TRUE(wait([&] { return ready.load(); }, 20.0));
  proprio_shm_reader* reader = nullptr;
  ASSERT_EQ(proprio_shm_open(o.shm.name.c_str(), &reader, nullptr, 0), PROPRIO_SHM_OK);
  struct Closer {
    proprio_shm_reader* r;
    ~Closer() { proprio_shm_close(r); }
  } closer{reader};
  proprio_shm_frame f{};
  const auto left_tracked = [&] {
    return proprio_shm_read_latest(reader, &f) == PROPRIO_SHM_OK &&
           (f.devices[1].status & PROPRIO_SHM_DEV_CONNECTED) &&
           (f.devices[1].status & PROPRIO_SHM_DEV_POSITION_TRACKED);
  };
  const ik::HandOffset index_left = ik::Mirrored(ik::OffsetFor(ik::ControllerModel::valve_index));
  const ik::HandOffset move_left = ik::Mirrored(ik::OffsetFor(ik::ControllerModel::ps_move));
  const auto hand_error = [&](const ik::HandOffset& offset) {
    const Pose device = from_shm(f.devices[1].pose);
    const glm::vec3 hand = from_shm(f.joints[ik::index(ik::Bone::leftHand)]).position_m;
    return glm::length(hand - ik::WristFromDevice(device, offset));
  };

  // Before: the Index's offset, and no arc (nothing in the left hand can teleport).
  ASSERT_TRUE(wait([&] { return rt->status().devices_running == 3; }, 20.0));
  ASSERT_TRUE(wait(left_tracked, 20.0)) << "the left Index controller never streamed";
  EXPECT_LT(hand_error(index_left), 2e-3f);
  EXPECT_GT(hand_error(move_left), 0.01f) << "the two offsets must differ, else this says nothing";
  EXPECT_FALSE(f.locomotion_flags & PROPRIO_SHM_LOCO_ARC_ACTIVE);

  // The swap.
  ASSERT_TRUE(rt->set_fake_plugged("left", false, error)) << error;
  ASSERT_TRUE(wait([&] { return rt->status().devices_running == 2; }, 20.0)) << "the Index was not let go";
  ASSERT_TRUE(rt->set_fake_plugged("spare", true, error)) << error;
  const bool arc = wait([&] { return left_tracked() && (f.locomotion_flags & PROPRIO_SHM_LOCO_ARC_ACTIVE); }, 20.0);
  ASSERT_TRUE(arc) << "the PS Move now in the left hand never drew an arc with its Move button: "
                      "the hand kept the Index's binding";
  EXPECT_LT(hand_error(move_left), 2e-3f) << "the PS Move's offset, mirrored";
  EXPECT_GT(hand_error(index_left), 0.01f) << "not the Index's any more";
  bool move_in_left = false;
  for (const auto& d : rt->devices()) move_in_left = move_in_left || (d.name == "psmove-zcm1" && d.role == "left hand");
  EXPECT_TRUE(move_in_left) << "the hub gave the spare PS Move the left hand";
}

}  // namespace
