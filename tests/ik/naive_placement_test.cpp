// The naive reference: pelvis straight below the head, limbs hanging, always `stand`.
#include <cmath>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "proprio/ik/naive_placement.hpp"

namespace proprio::ik {
namespace {

TEST(NaivePlacement, PelvisBelowHeadLimbsHanging) {
  const BodyDimensions b = MakeBodyDimensions(1.8f, 1.4f);
  BodyInput in;
  in.head = {{glm::vec3(0.3f, 1.7f, -0.2f), glm::angleAxis(0.5f, glm::vec3(0, 1, 0))}, true, false};
  BodyOutput out;
  NaivePlacementJob job{&in, &b, glm::vec3(0.0f), &out};
  ASSERT_TRUE(job.Validate());
  ASSERT_TRUE(job.Run());
  const glm::vec3 pelvis = out.joints_world[index(Bone::hips)].position_m;
  EXPECT_NEAR(pelvis.x, 0.3f, 1e-5f);
  EXPECT_NEAR(pelvis.z, -0.2f, 1e-5f);
  EXPECT_NEAR(1.7f - pelvis.y, b.head_joint_height_m - b.pelvis_height_m, 1e-5f);
  const glm::vec3 sh = out.joints_world[index(Bone::rightUpperArm)].position_m;
  const glm::vec3 wr = out.joints_world[index(Bone::rightHand)].position_m;
  EXPECT_NEAR(sh.x, wr.x, 1e-5f);
  EXPECT_NEAR(sh.y - wr.y, b.upper_arm_m + b.forearm_m, 1e-4f);
  EXPECT_EQ(out.posture, Posture::stand);
}

TEST(NaivePlacement, RejectsMissingOrNonFiniteHead) {
  const BodyDimensions b = MakeBodyDimensions(1.8f, 1.4f);
  BodyInput in;
  BodyOutput out;
  NaivePlacementJob job{&in, &b, glm::vec3(0.0f), &out};
  EXPECT_FALSE(job.Run());  // head invalid
  in.head = {{glm::vec3(NAN, 1.7f, 0.0f), glm::quat(1, 0, 0, 0)}, true, false};
  EXPECT_FALSE(job.Run());
  NaivePlacementJob no_out{&in, &b, glm::vec3(0.0f), nullptr};
  EXPECT_FALSE(no_out.Validate());
}

}  // namespace
}  // namespace proprio::ik
