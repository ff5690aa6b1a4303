// The solver loop's small parts: the fixed-grid schedule, the latency histogram, the
// doorbell, and the neck/arm models for untracked or lost devices.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "proprio/core/clock.hpp"
#include "proprio/daemon/doorbell.hpp"
#include "proprio/daemon/latency_histogram.hpp"
#include "proprio/daemon/pose_inference.hpp"
#include "proprio/daemon/solver_schedule.hpp"
#include "proprio/shm.h"

namespace {

using namespace proprio;
using namespace proprio::daemon;

TEST(SolverSchedule, KeepsAFixedGridWhateverTimeFramesArePublishedAt) {
  SolverSchedule s(1000, 2000, 1000);
  EXPECT_EQ(s.due_ns(), 3000);
  EXPECT_EQ(s.window_open_ns(), 2000);
  s.advance(2100);  // published early (doorbell): the next due time is still on the grid
  EXPECT_EQ(s.due_ns(), 5000);
  s.advance(5000);  // at the due time
  EXPECT_EQ(s.due_ns(), 7000);
  s.advance(7300);  // a little late: no drift
  EXPECT_EQ(s.due_ns(), 9000);
  // 1000 periods, whatever the publish offsets inside the windows: exactly 1000 frames' time.
  SolverSchedule g(0, 2000, 1000);
  for (int i = 0; i < 1000; ++i) g.advance(g.window_open_ns() + (i * 37) % 1000);
  EXPECT_EQ(g.due_ns(), 1001 * 2000);
}

TEST(SolverSchedule, FarBehindRestartsTheGridInsteadOfBursting) {
  SolverSchedule s(0, 2000, 1000);
  s.advance(1'000'000);  // a suspend: 500 periods late
  EXPECT_GT(s.due_ns(), 1'000'000);
  EXPECT_LE(s.due_ns(), 1'002'000);
  EXPECT_EQ(s.due_ns() % 2000, 0);
}

TEST(LatencyHistogram, PercentilesAreBucketUpperEdges) {
  LatencyHistogram h;
  EXPECT_EQ(h.quantile_ns(0.5), 0);
  for (int i = 0; i < 98; ++i) h.record(20'500);  // 20.5 us
  h.record(400'000);
  h.record(150'000'000);  // overflow
  EXPECT_EQ(h.count(), 100u);
  EXPECT_EQ(h.quantile_ns(0.50), 21'000);
  EXPECT_EQ(h.quantile_ns(0.98), 21'000);
  EXPECT_EQ(h.quantile_ns(0.99), 401'000);
  EXPECT_EQ(h.quantile_ns(1.0), 100'000'000);
  EXPECT_EQ(LatencyHistogram::bucket(-5), 0u);
  EXPECT_EQ(LatencyHistogram::upper_edge_ns(LatencyHistogram::bucket(2'345'000)), 2'400'000);
}

TEST(Doorbell, WakesTheWaiterOnARingAndTimesOutWithout) {
  Doorbell bell;
  const std::uint32_t seen = bell.seq();
  const std::int64_t t0 = monotonic_now_ns();
  EXPECT_FALSE(bell.wait(seen, t0 + 20'000'000));
  EXPECT_GE(monotonic_now_ns() - t0, 20'000'000) << "a wait without a ring lasts until its deadline, never less";
  // A ring ends the wait long before its deadline (a minute): a waiter that only woke at the
  // deadline would take the full minute. The ringer's pause is only there so that the ring
  // usually finds the waiter asleep; a ring before the wait passes the same way.
  std::thread ringer([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    bell.ring();
  });
  const std::int64_t t1 = monotonic_now_ns();
  EXPECT_TRUE(bell.wait(seen, t1 + 60'000'000'000));
  EXPECT_LT(monotonic_now_ns() - t1, 30'000'000'000);
  ringer.join();
  EXPECT_TRUE(bell.wait(seen, 0)) << "a ring before the wait is not lost";
}

DeviceState oriented(std::uint32_t extra) {
  DeviceState s;
  s.status = PROPRIO_SHM_DEV_CONNECTED | PROPRIO_SHM_DEV_ORIENTATION_TRACKED | extra;
  s.samples = 10;
  return s;
}

TEST(InferPositions, ImuOnlyHeadGetsTheNeckModelAndHandsTheArmModel) {
  const fusion::BodyLengths l = fusion::BodyLengths::from_height(1.75f);
  DeviceState head = oriented(0), left = oriented(0), right = oriented(0);
  InferenceResult result;
  InferPositionsJob job{&l, {0.0f, 1.56f, 0.0f}, {&head, &left, &right}, &result};
  ASSERT_TRUE(job.Run());
  EXPECT_TRUE(head.status & PROPRIO_SHM_DEV_POSITION_INFERRED);
  EXPECT_NEAR(head.T_world_device.position_m.y, 1.56f + l.neck_to_eye_up_m, 1e-4f);
  EXPECT_LT(head.T_world_device.position_m.z, 0.0f) << "the eyes are in front of the neck";
  EXPECT_TRUE(left.status & PROPRIO_SHM_DEV_POSITION_INFERRED);
  EXPECT_LT(left.T_world_device.position_m.x, 0.0f);
  EXPECT_GT(right.T_world_device.position_m.x, 0.0f);
  EXPECT_LT(right.T_world_device.position_m.y, 1.56f);
  EXPECT_EQ(result.frame_flags, PROPRIO_SHM_FRAME_LEFT_DEGRADED | PROPRIO_SHM_FRAME_RIGHT_DEGRADED);
}

TEST(InferPositions, TrackedDevicesAreLeftAloneAndALostOneDegrades) {
  const fusion::BodyLengths l = fusion::BodyLengths::from_height(1.75f);
  DeviceState head = oriented(PROPRIO_SHM_DEV_POSITION_TRACKED);
  head.T_world_device.position_m = {2.0f, 1.7f, -1.0f};
  DeviceState right = oriented(PROPRIO_SHM_DEV_POSITION_TRACKED);
  right.T_world_device.position_m = {2.3f, 1.2f, -1.4f};
  DeviceState left;  // unplugged: not connected, nothing tracked
  left.T_world_device.position_m = {0.0f, 0.0f, 0.0f};
  InferenceResult result;
  InferPositionsJob job{&l, {0.0f, 1.56f, 0.0f}, {&head, &left, &right}, &result};
  ASSERT_TRUE(job.Run());
  EXPECT_EQ(head.T_world_device.position_m, glm::vec3(2.0f, 1.7f, -1.0f));
  EXPECT_EQ(right.T_world_device.position_m, glm::vec3(2.3f, 1.2f, -1.4f));
  EXPECT_FALSE(right.status & PROPRIO_SHM_DEV_POSITION_INFERRED);
  EXPECT_TRUE(left.status & PROPRIO_SHM_DEV_POSITION_INFERRED);
  // The lost hand hangs off the tracked head's shoulders, not at the origin.
  EXPECT_NEAR(left.T_world_device.position_m.x, 2.0f - 0.5f * l.shoulder_width_m, 0.1f);
  EXPECT_LT(left.T_world_device.position_m.y, 1.5f);
  EXPECT_GT(left.T_world_device.position_m.y, 0.8f);
  EXPECT_EQ(result.frame_flags, PROPRIO_SHM_FRAME_LEFT_DEGRADED);
  // A lost head keeps its last pose and says so.
  head.status = 0;
  ASSERT_TRUE(job.Run());
  EXPECT_TRUE(result.frame_flags & PROPRIO_SHM_FRAME_HEAD_LOST);
  EXPECT_EQ(head.T_world_device.position_m, glm::vec3(2.0f, 1.7f, -1.0f));
}

}  // namespace
