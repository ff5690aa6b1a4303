// The elbow follows a sweeping hand without flipping: the bend plane turns smoothly and the
// elbow never jumps, including through the pose where the pole is parallel to the arm.
#include <cmath>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "proprio/ik/arm_ik.hpp"
#include "proprio/ik/hand_offset.hpp"
#include "proprio/ik/skeleton.hpp"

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
    if (!first) max_jump = std::max(max_jump, glm::length(out.elbow_m - last_elbow));
    last_elbow = out.elbow_m;
    first = false;
    EXPECT_NEAR(glm::length(out.elbow_m - out.shoulder_m), body.upper_arm_m, 1e-3f);
  }
  // 400 steps over ~0.4 m of hand travel: a flip would jump by ~2x the forearm length.
  EXPECT_LT(max_jump, 0.03f);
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
    if (i > 0) max_jump = std::max(max_jump, glm::length(out.elbow_m - last));
    last = out.elbow_m;
  }
  EXPECT_LT(max_jump, 0.05f);
}

}  // namespace
}  // namespace proprio::ik
