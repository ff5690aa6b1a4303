// The elbow follows a sweeping hand without flipping: the bend plane turns smoothly and the
// elbow never jumps, including through the pose where the pole is parallel to the arm.
#include <cmath>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "proprio/ik/arm_ik.hpp"
#include "proprio/ik/hand_offset.hpp"
#include "proprio/ik/skeleton.hpp"
#include "proprio_test/worst.hpp"

namespace proprio::ik {
namespace {

// The mocap wrist marker at its reference (relaxed) pose: the forearm leaves the wrist
// upwards, backwards and a little inwards, so a relaxed arm's elbow is behind the hand and
// at the body's side, not straight above the wrist or out in front.
TEST(ArmSweep, RelaxedWristMarkerElbowIsBehindAndInside) {
  const Pose identity{glm::vec3(0.3f, 1.0f, 0.0f), glm::quat(1.0f, 0.0f, 0.0f, 0.0f)};
  const glm::vec3 right = ForearmDirection(identity, OffsetFor(ControllerModel::wrist_marker));
  const glm::vec3 left = ForearmDirection(identity, Mirrored(OffsetFor(ControllerModel::wrist_marker)));
  EXPECT_NEAR(glm::length(right), 1.0f, 1e-5f);
  EXPECT_GT(right.y, 0.85f);   // mostly up
  EXPECT_GT(right.z, 0.25f);   // back (+z)
  EXPECT_LT(right.x, -0.05f);  // towards the body (-x for the right arm)
  EXPECT_GT(left.x, 0.05f);    // and +x for the left one
  EXPECT_NEAR(left.z, right.z, 1e-6f);
}

// The clavicle swings towards far reaches up or forward, never for a hanging arm: a
// straight arm at the side keeps its shoulder still however the reach share flickers.
TEST(ArmSweep, ClavicleMovesForForwardReachesNotForAHangingArm) {
  const BodyDimensions body = MakeBodyDimensions(1.75f, 1.55f);
  ArmSolver solver;
  ArmInput in;
  in.side = 1;
  in.upper_chest_m = {0.0f, body.upper_chest_height_m, 0.0f};
  in.body = &body;
  const float reach = body.upper_arm_m + body.forearm_m;
  const glm::vec3 rest{body.shoulder_half_width_m,
                       body.neck_height_m - body.shoulder_drop_m, body.shoulder_back_m};  // +z = back
  ArmOutput out;
  for (float share : {0.8f, 0.9f, 1.0f, 1.1f}) {
    in.wrist_target_m = rest - glm::vec3(0.0f, share * reach, 0.0f);
    in.forearm_dir = {0.0f, 1.0f, 0.0f};
    ASSERT_TRUE(solver.Run(in, out));
    EXPECT_LT(glm::length(out.shoulder_m - rest), 1e-4f) << "hanging arm, reach share " << share;
  }
  in.wrist_target_m = rest + glm::vec3(0.0f, 0.0f, -1.1f * reach);  // far forward
  in.forearm_dir = {0.0f, 0.0f, 1.0f};
  ASSERT_TRUE(solver.Run(in, out));
  EXPECT_LT(out.shoulder_m.z, rest.z - 0.02f) << "the shoulder comes forward for a far reach";
}

TEST(ArmSweep, NoElbowFlipAlongAHorizontalArc) {
  const BodyDimensions body = MakeBodyDimensions(1.75f, 1.55f);
  ArmSolver solver;
  ArmInput in;
  in.side = 1;
  in.upper_chest_m = {0.0f, body.upper_chest_height_m, 0.0f};
  in.body = &body;
  glm::vec3 last_elbow{0.0f};
  bool first = true;
  float max_jump = 0.0f;
  // Right hand sweeps from the far left, across the front, out to the right and behind.
  for (int i = 0; i <= 400; ++i) {
    const float a = -2.2f + 4.0f * static_cast<float>(i) / 400.0f;  // angle about +Y
    const float r = 0.42f;
    in.wrist_target_m = {r * std::sin(a), body.upper_chest_height_m - 0.05f, -r * std::cos(a)};
    // Forearm from the hand's orientation: back towards the body and down.
    in.forearm_dir = glm::normalize(glm::vec3(-0.3f * std::sin(a), -0.5f, 0.8f * std::cos(a)));
    ArmOutput out;
    ASSERT_TRUE(solver.Run(in, out));
    if (!first) max_jump = proprio::test::WorseOf(max_jump, glm::length(out.elbow_m - last_elbow));
    last_elbow = out.elbow_m;
    first = false;
    // Rigid away from full reach; within the soft IK's last soft_m the bones may stretch,
    // by at most (reach + soft_m) / (reach - soft_m) (two_bone_ik.hpp), never shrink.
    const float upper = glm::length(out.elbow_m - out.shoulder_m);
    const float reach = body.upper_arm_m + body.forearm_m;
    const float soft_m = ArmParams{}.soft_reach_share * reach;
    if (glm::length(out.wrist_m - out.shoulder_m) < reach - soft_m) {
      EXPECT_NEAR(upper, body.upper_arm_m, 1e-3f) << "step " << i;
    } else {
      EXPECT_GE(upper, body.upper_arm_m - 1e-3f) << "step " << i;
      EXPECT_LE(upper, body.upper_arm_m * (reach + soft_m) / (reach - soft_m)) << "step " << i;
    }
  }
  // 400 steps over ~0.4 m of hand travel: a flip would jump by ~2x the forearm length.
  EXPECT_LT(max_jump, 0.03f);
}

// A nearly straight arm whose forearm hint (from the hand's orientation) passes through the
// shoulder-wrist line: the hint's bend plane turns half-way round between two frames, and the
// elbow followed it (respond_normal: 2.5 cm in one frame at 30 fps). Now the hint fades into
// the last frame's plane near the line, so the elbow travels over many frames instead.
TEST(ArmSweep, StraightArmHintThroughTheLineTurnsTheElbowGradually) {
  const BodyDimensions body = MakeBodyDimensions(1.75f, 1.55f);
  for (float hand_pole_full_share : {0.0f, ArmParams{}.hand_pole_full_share}) {
    ArmParams params;
    params.hand_pole_full_share = hand_pole_full_share;
    ArmSolver solver(params);
    ArmInput in;
    in.side = 1;
    in.upper_chest_m = {0.0f, body.upper_chest_height_m, 0.0f};
    in.body = &body;
    ArmOutput out;
    in.hand_valid = false;
    ASSERT_TRUE(solver.Run(in, out));  // where the shoulder is
    const glm::vec3 shoulder = out.shoulder_m;
    const float reach = body.upper_arm_m + body.forearm_m;
    // Forward and a little out, at 97 % of the reach.
    const glm::vec3 axis = glm::normalize(glm::vec3(0.3f, 0.0f, -1.0f));
    in.wrist_target_m = shoulder + axis * (0.97f * reach);
    in.hand_valid = true;
    const glm::vec3 side = glm::normalize(glm::cross(axis, glm::vec3(0.0f, 1.0f, 0.0f)));
    float max_step = 0.0f, travel = 0.0f;
    glm::vec3 last{0.0f}, first{0.0f};
    // The forearm leaves the hand back along the arm, its sideways lean going from +0.3 to
    // -0.3 over 60 frames (it crosses the line between frames 29 and 30).
    for (int i = 0; i < 60; ++i) {
      const float k = 0.3f - 0.6f * (static_cast<float>(i) + 0.5f) / 60.0f;
      in.forearm_dir = glm::normalize(-axis + k * side);
      ASSERT_TRUE(solver.Run(in, out));
      if (i == 0) first = out.elbow_m;
      else max_step = proprio::test::WorseOf(max_step, glm::length(out.elbow_m - last));
      last = out.elbow_m;
    }
    travel = glm::length(last - first);
    if (hand_pole_full_share == 0.0f) {
      EXPECT_GT(max_step, 0.5f * travel) << "without the fade, most of the turn is one frame (what this guards)";
    } else {
      EXPECT_LT(max_step, 0.25f * travel) << "step " << max_step << " m of " << travel << " m";
      EXPECT_GT(travel, 0.01f) << "the elbow still goes over to the hint's new side";
    }
  }
}

TEST(ArmSweep, NoFlipWhenThePoleLinesUpWithTheArm) {
  const BodyDimensions body = MakeBodyDimensions(1.75f, 1.55f);
  ArmSolver solver;
  ArmInput in;
  in.side = 0;
  in.upper_chest_m = {0.0f, body.upper_chest_height_m, 0.0f};
  in.body = &body;
  glm::vec3 last{0.0f};
  float max_jump = 0.0f;
  for (int i = 0; i <= 200; ++i) {
    const float t = static_cast<float>(i) / 200.0f;
    // The hand rises from hanging to overhead in front, with the forearm direction fixed
    // straight up: at some point the hint is parallel to shoulder->wrist.
    const float a = 3.0f * t;
    in.wrist_target_m = glm::vec3(-0.2f, body.upper_chest_height_m, 0.0f) +
                        0.45f * glm::vec3(0.0f, -std::cos(a), -std::sin(a));
    in.forearm_dir = {0.0f, 1.0f, 0.0f};
    ArmOutput out;
    ASSERT_TRUE(solver.Run(in, out));
    if (i > 0) max_jump = proprio::test::WorseOf(max_jump, glm::length(out.elbow_m - last));
    last = out.elbow_m;
    // The elbow follows the hand on every frame (a stuck elbow would pass the jump bound):
    // both bones keep their lengths.
    EXPECT_NEAR(glm::length(out.elbow_m - out.shoulder_m), body.upper_arm_m, 1e-3f) << "frame " << i;
    EXPECT_NEAR(glm::length(out.wrist_m - out.elbow_m), body.forearm_m, 1e-3f) << "frame " << i;
    EXPECT_LT(glm::length(out.wrist_m - in.wrist_target_m), 1e-3f) << "frame " << i << ": the wrist is on its target";
  }
  EXPECT_LT(max_jump, 0.05f);
}

}  // namespace
}  // namespace proprio::ik
