// Two-bone IK: reachable targets are met with rigid bones, unreachable ones give a straight
// limb towards them, flexion limits hold, degenerate input stays finite.
#include <cmath>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "proprio/ik/two_bone_ik.hpp"

namespace proprio::ik {
namespace {

TwoBoneInput Arm(const glm::vec3& target) {
  TwoBoneInput in;
  in.root_m = {0.0f, 1.4f, 0.0f};
  in.target_m = target;
  in.upper_m = 0.30f;
  in.lower_m = 0.25f;
  in.pole = {0.0f, -1.0f, 0.3f};
  return in;
}

TEST(TwoBoneIk, ReachableTargetIsMetWithRigidBones) {
  // Default limits: reachable from ~0.16 m (150 deg of flexion) to 0.55 m (straight).
  for (float d : {0.16f, 0.2f, 0.35f, 0.5f, 0.549f}) {
    const TwoBoneInput in = Arm(glm::vec3(0.0f, 1.4f, 0.0f) + d * glm::normalize(glm::vec3(1.0f, 0.0f, -0.1f)));
    const TwoBoneOutput out = SolveTwoBone(in);
    EXPECT_TRUE(out.reached) << d;
    EXPECT_NEAR(glm::length(out.end_m - in.target_m), 0.0f, 1e-4f) << d;
    EXPECT_NEAR(glm::length(out.middle_m - in.root_m), in.upper_m, 1e-4f);
    EXPECT_NEAR(glm::length(out.end_m - out.middle_m), in.lower_m, 1e-4f);
  }
}

TEST(TwoBoneIk, TooCloseForTheFlexionLimitIsNotReached) {
  const TwoBoneOutput out = SolveTwoBone(Arm({0.1f, 1.4f, 0.0f}));
  EXPECT_FALSE(out.reached);
  EXPECT_LE(out.flex_rad, 2.6f + 1e-3f);
}

TEST(TwoBoneIk, ElbowBendsTowardsThePole) {
  const TwoBoneInput in = Arm({0.4f, 1.4f, 0.0f});
  const TwoBoneOutput out = SolveTwoBone(in);
  EXPECT_LT(out.middle_m.y, 1.4f - 0.05f);  // pole points down
}

TEST(TwoBoneIk, OutOfReachGivesStraightLimbTowardsTarget) {
  const TwoBoneInput in = Arm({1.0f, 1.4f, 0.0f});
  const TwoBoneOutput out = SolveTwoBone(in);
  EXPECT_FALSE(out.reached);
  EXPECT_NEAR(out.flex_rad, 0.0f, 1e-3f);
  EXPECT_NEAR(glm::length(out.end_m - in.root_m), 0.55f, 1e-4f);
  EXPECT_NEAR(out.end_m.y, 1.4f, 1e-4f);  // along the line to the target
}

TEST(TwoBoneIk, FlexionLimitsHold) {
  TwoBoneInput in = Arm({0.02f, 1.4f, 0.0f});  // would need ~170 deg of flexion
  in.max_flex_rad = 2.0f;
  const TwoBoneOutput folded = SolveTwoBone(in);
  EXPECT_FALSE(folded.reached);
  EXPECT_LE(folded.flex_rad, 2.0f + 1e-3f);
  in = Arm({0.55f, 1.4f, 0.0f});
  in.min_flex_rad = 0.3f;  // never fully straight
  const TwoBoneOutput straight = SolveTwoBone(in);
  EXPECT_GE(straight.flex_rad, 0.3f - 1e-3f);
  EXPECT_FALSE(straight.reached);
}

TEST(TwoBoneIk, DegenerateInputStaysFinite) {
  TwoBoneInput in = Arm({0.0f, 1.4f, 0.0f});  // target on the root
  in.pole = {0.0f, 0.0f, 0.0f};
  TwoBoneOutput out = SolveTwoBone(in);
  EXPECT_TRUE(std::isfinite(out.middle_m.x + out.middle_m.y + out.middle_m.z));
  in.target_m = {NAN, 0.0f, 0.0f};
  out = SolveTwoBone(in);
  EXPECT_TRUE(std::isfinite(out.middle_m.x + out.middle_m.y + out.middle_m.z));
  EXPECT_TRUE(std::isfinite(out.end_m.x + out.end_m.y + out.end_m.z));
  EXPECT_FALSE(out.reached);
}

}  // namespace
}  // namespace proprio::ik
