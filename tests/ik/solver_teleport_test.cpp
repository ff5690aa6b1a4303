// BodySolver publishes the teleport arc while the button is held and moves the world
// offset on release (the arc itself is tested with TeleportJob in tests/ik_posture).
#include <cmath>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "proprio/ik/body_solver.hpp"

namespace proprio::ik {
namespace {

TEST(BodySolverTeleport, ArcWhileHeldOffsetMovesOnRelease) {
  BodySolver solver;
  BodyOutput out;
  const glm::quat aim_down = glm::angleAxis(-0.5f, glm::vec3(1, 0, 0));  // pitched 29 deg down
  int teleported_frames = 0;
  for (int f = 0; f < 40; ++f) {
    BodyInput in;
    in.t_ns = 1'000'000'000 + f * 11'111'111;
    in.head = {{glm::vec3(0.0f, 1.7f, 0.0f), glm::quat(1, 0, 0, 0)}, true, false};
    in.left_hand = {{glm::vec3(-0.25f, 1.0f, -0.2f), glm::quat(1, 0, 0, 0)}, true, false};
    in.right_hand = {{glm::vec3(0.25f, 1.2f, -0.3f), aim_down}, true, false};
    in.right_input.teleport_pressed = f < 30;
    ASSERT_TRUE(solver.Run(in, out));
    // The confirm is one frame: the first one after the release, never while aiming.
    if (out.locomotion.teleported) {
      ++teleported_frames;
      EXPECT_EQ(f, 30);
    }
    if (f == 29) {
      EXPECT_TRUE(out.locomotion.arc_active);
      EXPECT_TRUE(out.locomotion.target_valid);
      EXPECT_GT(out.locomotion.arc_point_count, 2u);
      EXPECT_NEAR(out.locomotion.target.position_m.y, 0.0f, 0.02f);
      EXPECT_LT(out.locomotion.target.position_m.z, -0.5f);  // in front
    }
  }
  EXPECT_FALSE(out.locomotion.arc_active);
  EXPECT_GT(glm::length(out.locomotion.world_offset.position_m), 0.5f);
  EXPECT_EQ(teleported_frames, 1);
}

// The frame after the confirm has no usable aim pose (the teleporting controller lost, its
// position NaN), so the teleport cannot run at all: the flag must still be gone, one
// frame per jump, and the offset stays where the jump put it.
TEST(BodySolverTeleport, TheFlagIsClearedAfterTheConfirmAlsoWithoutAnAimPose) {
  BodySolver solver;
  BodyOutput out;
  const glm::quat aim_down = glm::angleAxis(-0.5f, glm::vec3(1, 0, 0));
  Pose jumped{};
  for (int f = 0; f < 32; ++f) {
    BodyInput in;
    in.t_ns = 1'000'000'000 + f * 11'111'111;
    in.head = {{glm::vec3(0.0f, 1.7f, 0.0f), glm::quat(1, 0, 0, 0)}, true, false};
    in.left_hand = {{glm::vec3(-0.25f, 1.0f, -0.2f), glm::quat(1, 0, 0, 0)}, true, false};
    in.right_hand = {{glm::vec3(0.25f, 1.2f, -0.3f), aim_down}, true, false};
    if (f == 31) in.right_hand = {{glm::vec3(NAN), aim_down}, false, false};
    in.right_input.teleport_pressed = f < 30;
    ASSERT_TRUE(solver.Run(in, out));
    if (f == 30) {
      ASSERT_TRUE(out.locomotion.teleported) << "the release confirms";
      jumped = out.locomotion.world_offset;
    }
  }
  EXPECT_FALSE(out.locomotion.teleported) << "the frame after the confirm is no jump";
  EXPECT_GT(glm::length(jumped.position_m), 0.5f);
  EXPECT_EQ(out.locomotion.world_offset.position_m, jumped.position_m);
}

}  // namespace
}  // namespace proprio::ik
