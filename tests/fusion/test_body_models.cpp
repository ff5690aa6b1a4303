#include <cmath>

#include <gtest/gtest.h>

#include "proprio/fusion/body_models.hpp"

namespace proprio::fusion {
namespace {

constexpr float kTol = 1e-4f;

TEST(NeckModel, EyesRotateAboutThePivot) {
  const BodyLengths l = BodyLengths::from_height(1.75f);
  EXPECT_NEAR(l.neck_to_eye_up_m, 0.075f, 0.002f);
  EXPECT_NEAR(l.neck_to_eye_forward_m, 0.080f, 0.002f);
  const glm::vec3 pivot(0.0f, 1.56f, 0.0f);
  DevicePose head;
  NeckModelJob job{&l, pivot, &head};
  ASSERT_TRUE(job.Run());
  // Level: eyes above and in front (-Z) of the pivot.
  EXPECT_NEAR(head.T_world_device.position_m.y, pivot.y + l.neck_to_eye_up_m, kTol);
  EXPECT_NEAR(head.T_world_device.position_m.z, -l.neck_to_eye_forward_m, kTol);
  EXPECT_TRUE(head.flags & kPosePositionInferred);
  // Any orientation keeps the eye-pivot distance; pitching down 90 deg puts the eyes below
  // the forward offset's height.
  const float lever = std::hypot(l.neck_to_eye_up_m, l.neck_to_eye_forward_m);
  head.T_world_device.orientation = glm::angleAxis(-1.5707963f, glm::vec3(1, 0, 0));
  head.angular_velocity_radps = glm::vec3(-1.0f, 0.0f, 0.0f);
  ASSERT_TRUE(job.Run());
  EXPECT_NEAR(glm::length(head.T_world_device.position_m - pivot), lever, kTol);
  EXPECT_NEAR(head.T_world_device.position_m.y, pivot.y - l.neck_to_eye_forward_m, kTol);
  // v = omega x r: perpendicular to the lever arm, |v| = |omega| |r|.
  const glm::vec3 r = head.T_world_device.position_m - pivot;
  EXPECT_NEAR(glm::dot(head.linear_velocity_mps, r), 0.0f, kTol);
  EXPECT_NEAR(glm::length(head.linear_velocity_mps), lever, kTol);
}

TEST(ArmModel, SegmentLengthsAndRestPose) {
  const BodyLengths l = BodyLengths::from_height(1.75f);
  const glm::vec3 pivot(0.0f, 1.5f, 0.0f);
  DevicePose head;
  DevicePose right;
  ArmJoints j;
  ArmModelJob job{&l, Side::right, pivot, &head, 0.0f, &right, &j};
  ASSERT_TRUE(job.Run());
  EXPECT_NEAR(glm::length(j.elbow_m - j.shoulder_m), l.upper_arm_m, kTol);
  EXPECT_NEAR(glm::length(j.wrist_m - j.elbow_m), l.forearm_m, kTol);
  EXPECT_GT(j.shoulder_m.x, 0.0f);              // right side is +X
  EXPECT_NEAR(j.elbow_m.x, j.shoulder_m.x, kTol);  // upper arm hangs straight down
  EXPECT_LT(j.elbow_m.y, j.shoulder_m.y);
  EXPECT_NEAR(j.wrist_m.z, j.elbow_m.z - l.forearm_m, kTol);  // forearm points forward
  EXPECT_TRUE(right.flags & kPosePositionInferred);

  // Mirror image on the left.
  DevicePose left;
  ArmJoints jl;
  ArmModelJob left_job{&l, Side::left, pivot, &head, 0.0f, &left, &jl};
  ASSERT_TRUE(left_job.Run());
  EXPECT_NEAR(jl.wrist_m.x, -j.wrist_m.x, kTol);
  EXPECT_NEAR(jl.wrist_m.y, j.wrist_m.y, kTol);
}

TEST(ArmModel, FollowsControllerAndTorsoHeading) {
  const BodyLengths l = BodyLengths::from_height(1.75f);
  const glm::vec3 pivot(0.0f, 1.5f, 0.0f);
  DevicePose head;
  DevicePose ctrl;
  ArmJoints j0;
  ArmJoints j1;
  ArmModelJob job{&l, Side::right, pivot, &head, 0.0f, &ctrl, &j0};
  ASSERT_TRUE(job.Run());
  // Raising the controller 60 deg lifts the wrist and moves the elbow forward.
  ctrl.T_world_device.orientation = glm::angleAxis(1.047f, glm::vec3(1, 0, 0));
  job.joints = &j1;
  job.dt_s = 0.01f;
  ASSERT_TRUE(job.Run());
  EXPECT_GT(j1.wrist_m.y, j0.wrist_m.y + 0.1f);
  EXPECT_LT(j1.elbow_m.z, j0.elbow_m.z);
  EXPECT_GT(glm::length(ctrl.linear_velocity_mps), 1.0f);  // moved > 1 cm in 10 ms
  EXPECT_NEAR(glm::length(j1.elbow_m - j1.shoulder_m), l.upper_arm_m, kTol);

  // Head (and torso) turned 90 deg left with the controller: the arm turns with the body.
  const glm::quat left90 = glm::angleAxis(1.5707963f, glm::vec3(0, 1, 0));
  head.T_world_device.orientation = left90;
  ctrl.T_world_device.orientation = left90;
  ArmJoints j2;
  job.joints = &j2;
  ASSERT_TRUE(job.Run());
  const glm::vec3 expect = pivot + left90 * (j0.wrist_m - pivot);
  EXPECT_NEAR(j2.wrist_m.x, expect.x, kTol);
  EXPECT_NEAR(j2.wrist_m.z, expect.z, kTol);
}

TEST(ArmModel, YawOnlyHandlesLookingStraightDown) {
  const glm::quat down = glm::angleAxis(-1.5707963f, glm::vec3(1, 0, 0));
  const glm::quat y = yaw_only(down);
  EXPECT_NEAR(std::fabs(y.w), 1.0f, 1e-4f);  // still facing north
  const glm::quat turned = glm::angleAxis(0.7f, glm::vec3(0, 1, 0)) * down;
  const glm::quat yt = yaw_only(turned);
  EXPECT_NEAR(2.0f * std::atan2(yt.y, yt.w), 0.7f, 1e-3f);
}

TEST(ArmModel, InvalidInputsAreRefused) {
  ArmModelJob job;
  EXPECT_FALSE(job.Validate());
  EXPECT_FALSE(job.Run());
  NeckModelJob neck;
  EXPECT_FALSE(neck.Run());
}

}  // namespace
}  // namespace proprio::fusion
