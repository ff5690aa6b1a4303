// Forearm twist: the hand's roll about the forearm, measured against a side-mirrored rest
// reference (the elbow's hinge axis turned outwards), so a relaxed arm has none on either
// side and mirrored poses twist by mirrored (opposite-sign) amounts; the forearm bone takes
// ArmParams::forearm_twist_share of it, continuously along a roll sweep.
#include <array>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "proprio/ik/arm_ik.hpp"
#include "proprio/ik/body_solver.hpp"
#include "proprio/ik/bone_frames.hpp"
#include "proprio/ik/hand_offset.hpp"
#include "proprio/ik/skeleton.hpp"
#include "proprio/ik/skeleton_pose.hpp"
#include "proprio_test/worst.hpp"

namespace proprio::ik {
namespace {

constexpr float kDeg = 3.14159265f / 180.0f;

struct ArmPose {
  glm::vec3 wrist_m{0.0f};
  glm::vec3 forearm_dir{0.0f, 1.0f, 0.0f};
  glm::quat hand{1.0f, 0.0f, 0.0f, 0.0f};
};

// The same pose on the other side: x negated; a rotation conjugated by the mirror
// diag(-1, 1, 1) is the quaternion (w, x, -y, -z).
ArmPose Mirror(const ArmPose& p) {
  ArmPose m = p;
  m.wrist_m.x = -p.wrist_m.x;
  m.forearm_dir.x = -p.forearm_dir.x;
  m.hand = glm::quat(p.hand.w, p.hand.x, -p.hand.y, -p.hand.z);
  return m;
}

class ArmTwist : public ::testing::Test {
 protected:
  const BodyDimensions body = MakeBodyDimensions(1.75f, 1.55f);
  // Where the upper arm starts with an identity torso (+z = back), before any clavicle swing.
  glm::vec3 Shoulder(int side) const {
    const float s = side == 0 ? -1.0f : 1.0f;
    return {s * body.shoulder_half_width_m, body.neck_height_m - body.shoulder_drop_m, body.shoulder_back_m};
  }
  // A relaxed arm at the side, slightly bent, the hand (wrist marker) at its reference pose.
  ArmPose Relaxed(int side) const {
    ArmPose p;
    p.wrist_m = Shoulder(side) + glm::vec3(0.0f, -0.50f, -0.12f);
    const HandOffset right = OffsetFor(ControllerModel::wrist_marker);
    p.forearm_dir = ForearmDirection(Pose{p.wrist_m, p.hand}, side == 0 ? Mirrored(right) : right);
    return p;
  }
  ArmOutput Solve(ArmSolver& solver, int side, const ArmPose& p) const {
    ArmInput in;
    in.side = side;
    in.upper_chest_m = {0.0f, body.upper_chest_height_m, 0.0f};
    in.body = &body;
    in.wrist_target_m = p.wrist_m;
    in.forearm_dir = p.forearm_dir;
    in.hand_orientation = p.hand;
    ArmOutput out;
    EXPECT_TRUE(solver.Run(in, out));
    return out;
  }
  ArmOutput Solve(int side, const ArmPose& p) const {
    ArmSolver solver;
    return Solve(solver, side, p);
  }
};

TEST_F(ArmTwist, RelaxedArmHasNoTwistOnEitherSide) {
  for (int side : {0, 1}) {
    const ArmOutput out = Solve(side, Relaxed(side));
    EXPECT_LT(std::fabs(out.forearm_twist_rad), 5.0f * kDeg)
        << "side " << side << ": " << out.forearm_twist_rad / kDeg << " deg";
  }
}

// Mirrored arm poses (reaching, raised, rolled) twist by opposite amounts about their
// (mirrored) forearm axes, i.e. by the same anatomical roll.
TEST_F(ArmTwist, MirroredPosesGiveMirroredTwists) {
  std::array<ArmPose, 3> poses{};
  poses[0] = Relaxed(1);
  poses[0].hand = glm::angleAxis(40.0f * kDeg, glm::vec3(0.0f, 1.0f, 0.0f));
  poses[1].wrist_m = Shoulder(1) + glm::vec3(-0.1f, -0.05f, -0.42f);  // reaching forward
  poses[1].forearm_dir = glm::normalize(glm::vec3(0.2f, 0.1f, 1.0f));
  poses[1].hand = glm::angleAxis(-70.0f * kDeg, glm::normalize(glm::vec3(0.1f, 0.2f, -1.0f)));
  poses[2].wrist_m = Shoulder(1) + glm::vec3(0.15f, 0.35f, -0.2f);  // raised, out and forward
  poses[2].forearm_dir = glm::normalize(glm::vec3(0.3f, -1.0f, 0.4f));
  poses[2].hand = glm::angleAxis(1.2f, glm::normalize(glm::vec3(0.4f, -0.6f, 0.3f)));
  float largest = 0.0f;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const ArmOutput right = Solve(1, poses[i]);
    const ArmOutput left = Solve(0, Mirror(poses[i]));
    EXPECT_NEAR(left.forearm_twist_rad, -right.forearm_twist_rad, 1e-3f) << "pose " << i;
    EXPECT_NEAR(left.elbow_m.x, -right.elbow_m.x, 1e-4f) << "pose " << i << ": the elbows mirror too";
    largest = std::max(largest, std::fabs(right.forearm_twist_rad));
  }
  EXPECT_GT(largest, 10.0f * kDeg) << "the poses must twist (else the test says nothing)";
}

// A hand rolled about the forearm: the forearm bone takes the documented share of the roll,
// 45 deg of a 90 deg roll (ArmParams::forearm_twist_share 0.5), the same on both sides
// (opposite signs for mirrored rolls); and nothing moves but the twist.
TEST_F(ArmTwist, HandRollGivesTheForearmItsShare) {
  for (int side : {0, 1}) {
    const ArmPose base = Relaxed(side);
    const ArmOutput b = Solve(side, base);
    const glm::vec3 fore = glm::normalize(b.wrist_m - b.elbow_m);
    for (float roll_deg : {90.0f, -90.0f}) {
      ArmPose rolled = base;
      rolled.hand = glm::angleAxis(roll_deg * kDeg, fore) * base.hand;
      const ArmOutput r = Solve(side, rolled);
      EXPECT_NEAR((r.forearm_twist_rad - b.forearm_twist_rad) / kDeg, 0.5f * roll_deg, 0.5f)
          << "side " << side << ", roll " << roll_deg;
      EXPECT_LT(glm::length(r.elbow_m - b.elbow_m), 1e-6f) << "the twist moves no joint";
    }
  }
}

// Rolling the hand from -170 to +170 deg about the forearm (one solver, frame by frame):
// the twist follows in small steps, never jumping (a flip of the reference would jump by
// ~180 deg x share), and ends 340 deg x share from where it started.
TEST_F(ArmTwist, RollSweepHasNoDiscontinuity) {
  for (int side : {0, 1}) {
    ArmSolver solver;
    const ArmPose base = Relaxed(side);
    const ArmOutput b = Solve(side, base);
    const glm::vec3 fore = glm::normalize(b.wrist_m - b.elbow_m);
    float first = 0.0f, last = 0.0f, max_step = 0.0f;
    for (int deg = -170; deg <= 170; ++deg) {
      ArmPose p = base;
      p.hand = glm::angleAxis(static_cast<float>(deg) * kDeg, fore) * base.hand;
      const float t = Solve(solver, side, p).forearm_twist_rad;
      if (deg == -170) first = t;
      else max_step = proprio::test::WorseOf(max_step, std::fabs(t - last));
      last = t;
    }
    EXPECT_LT(max_step, 1.0f * kDeg) << "side " << side << ": 1 deg of roll, 0.5 deg of twist per step";
    EXPECT_NEAR((last - first) / kDeg, 0.5f * 340.0f, 1.0f) << "side " << side;
  }
}

// Past +-180 deg (a controller rolled further than a wrist can go) the twist stays continuous
// frame to frame instead of flipping the forearm by 180 x share.
TEST_F(ArmTwist, RollThroughHalfATurnDoesNotFlipTheForearm) {
  ArmSolver solver;
  const ArmPose base = Relaxed(1);
  const ArmOutput b = Solve(1, base);
  const glm::vec3 fore = glm::normalize(b.wrist_m - b.elbow_m);
  float first = 0.0f, last = 0.0f, max_step = 0.0f;
  for (int deg = 150; deg <= 210; ++deg) {
    ArmPose p = base;
    p.hand = glm::angleAxis(static_cast<float>(deg) * kDeg, fore) * base.hand;
    const float t = Solve(solver, 1, p).forearm_twist_rad;
    if (deg == 150) first = t;
    else max_step = proprio::test::WorseOf(max_step, std::fabs(t - last));
    last = t;
  }
  EXPECT_LT(max_step, 1.0f * kDeg);
  // A twist stuck at one value has no steps either: it must go on turning through 180 deg.
  EXPECT_NEAR((last - first) / kDeg, 0.5f * 60.0f, 1.0f);
}

// Rolled to +260 deg, back, to -260 deg and back again (one solver, 1 deg a frame): the
// roll is unwrapped through +-180 deg on the way out and again on the way back, so the
// twist moves 0.5 deg a frame throughout, peaks at +-130 deg (share x 260) from the start
// and returns exactly to it, not a turn x share away. 260, not 270: the relaxed start is a
// few degrees off the rest reference, and past +-270 deg from it
// (ArmParams::max_hand_roll_rad) the roll wraps on purpose.
TEST_F(ArmTwist, RollTo260DegAndBackStaysUnwrappedAndReturns) {
  constexpr int kPeakDeg = 260;
  ASSERT_LT(static_cast<float>(kPeakDeg + 5) * kDeg, ArmParams{}.max_hand_roll_rad);
  std::vector<int> sweep;
  for (int d = 0; d < kPeakDeg; ++d) sweep.push_back(d);
  for (int d = kPeakDeg; d > -kPeakDeg; --d) sweep.push_back(d);
  for (int d = -kPeakDeg; d <= 0; ++d) sweep.push_back(d);
  for (int side : {0, 1}) {
    ArmSolver solver;
    const ArmPose base = Relaxed(side);
    const ArmOutput b = Solve(side, base);
    const glm::vec3 fore = glm::normalize(b.wrist_m - b.elbow_m);
    float first = 0.0f, last = 0.0f, max_step = 0.0f, high = -1e9f, low = 1e9f;
    for (std::size_t i = 0; i < sweep.size(); ++i) {
      ArmPose p = base;
      p.hand = glm::angleAxis(static_cast<float>(sweep[i]) * kDeg, fore) * base.hand;
      const float t = Solve(solver, side, p).forearm_twist_rad;
      if (i == 0) first = t;
      else max_step = proprio::test::WorseOf(max_step, std::fabs(t - last));
      high = std::max(high, t);
      low = std::min(low, t);
      last = t;
    }
    EXPECT_LT(max_step, 1.0f * kDeg) << "side " << side << ": 1 deg of roll, 0.5 deg of twist per frame";
    EXPECT_NEAR((high - first) / kDeg, 0.5f * kPeakDeg, 1.0f) << "side " << side;
    EXPECT_NEAR((low - first) / kDeg, -0.5f * kPeakDeg, 1.0f) << "side " << side;
    EXPECT_NEAR(last, first, 1e-3f) << "side " << side << ": back where it started, unwound";
  }
}

TEST_F(ArmTwist, UntrackedHandHasNoTwist) {
  ArmPose p = Relaxed(1);
  p.hand = glm::angleAxis(1.0f, glm::vec3(0.0f, 0.0f, 1.0f));
  ArmSolver solver;
  ArmInput in;
  in.side = 1;
  in.upper_chest_m = {0.0f, body.upper_chest_height_m, 0.0f};
  in.body = &body;
  in.hand_orientation = p.hand;  // the solver passes the head's orientation here
  in.hand_valid = false;
  ArmOutput out;
  ASSERT_TRUE(solver.Run(in, out));
  EXPECT_EQ(out.forearm_twist_rad, 0.0f);
}

// The solver's lowerArm bones: the twist on top of the bone's swing from its rest direction,
// for a relaxed stance holding Touch controllers level (identity orientation), with the
// default (non-zero) headset offset: (almost) none, and mirrored between the sides.
float BoneTwist(const BodyOutput& out, const glm::quat& q_heading, Bone lower, Bone hand) {
  const glm::vec3 fore = out.joints_world[index(hand)].position_m - out.joints_world[index(lower)].position_m;
  const glm::quat swing = BoneOrientation(q_heading, RestDirection(lower), fore);
  const glm::quat d = glm::normalize(out.joints_world[index(lower)].orientation * glm::conjugate(swing));
  // d is a rotation about the forearm axis: its angle, signed along the axis.
  const glm::vec3 axis = glm::normalize(fore);
  return 2.0f * std::atan2(glm::dot(glm::vec3(d.x, d.y, d.z), axis), d.w);
}

TEST(ArmTwistSolver, RelaxedStanceHasNoForearmTwistAndRollsMirror) {
  BodySolverConfig cfg;
  cfg.auto_tpose = false;
  BodySolver solver(cfg);
  const BodyDimensions& b = solver.dimensions();
  BodyOutput out;
  const auto frame = [&](int f, float roll_rad) {
    BodyInput in;
    in.t_ns = 1'000'000'000 + static_cast<std::int64_t>(f) * 11'111'111;
    in.head = {{glm::vec3(0.0f, b.head_joint_height_m + 0.09f, -0.08f), glm::quat(1, 0, 0, 0)}, true, false};
    // Controllers held level at the sides in front of the hips; rolled by +-roll about the
    // direction the forearm leaves them (so the elbow hint stays put): a mirrored pair.
    const float y = 0.50f * b.height_m;
    const glm::vec3 f_right = OffsetFor(ControllerModel::oculus_touch).forearm_in_device;
    const glm::vec3 f_left = Mirrored(OffsetFor(ControllerModel::oculus_touch)).forearm_in_device;
    in.left_hand = {{glm::vec3(-0.2f, y, -0.15f), glm::angleAxis(-roll_rad, glm::normalize(f_left))}, true, false};
    in.right_hand = {{glm::vec3(0.2f, y, -0.15f), glm::angleAxis(roll_rad, glm::normalize(f_right))}, true, false};
    return in;
  };
  for (int f = 0; f < 30; ++f) ASSERT_TRUE(solver.Run(frame(f, 0.0f), out));
  const glm::quat q_heading = HeadingRotation(solver.diagnostics().heading_rad);
  const float left = BoneTwist(out, q_heading, Bone::leftLowerArm, Bone::leftHand);
  const float right = BoneTwist(out, q_heading, Bone::rightLowerArm, Bone::rightHand);
  // +-5.7 deg today (the elbow points a little out, the torso pole's share): near none, and
  // mirrored; the unmirrored reference gave the right forearm -84 deg and the left -6.
  EXPECT_LT(std::fabs(left), 8.0f * kDeg) << left / kDeg << " deg";
  EXPECT_LT(std::fabs(right), 8.0f * kDeg) << right / kDeg << " deg";
  EXPECT_NEAR(left, -right, 0.5f * kDeg);
  for (int f = 30; f < 60; ++f) ASSERT_TRUE(solver.Run(frame(f, 0.6f), out));
  const float left_r = BoneTwist(out, q_heading, Bone::leftLowerArm, Bone::leftHand);
  const float right_r = BoneTwist(out, q_heading, Bone::rightLowerArm, Bone::rightHand);
  EXPECT_NEAR(left_r, -right_r, 2.0f * kDeg) << "mirrored rolls twist the forearms oppositely";
  EXPECT_GT(std::fabs(right_r - right), 10.0f * kDeg) << "and the roll does twist them";
}

// The same through the whole solver, on the rightLowerArm bone: the right controller rolled
// about the direction the forearm leaves it, about the wrist (which stays put, as does the
// elbow hint), 2 deg a frame at 90 Hz to +260 deg and back. The bone turns by about a degree
// a frame, never by the ~180 deg (a turn x share) a wrapped roll would flip it, its twist
// peaks near share x 260 deg (negative: the roll is about wrist -> elbow, the twist is signed
// along elbow -> wrist), and it comes back to its start orientation.
TEST(ArmTwistSolver, ForearmBoneFollowsARollTo260DegAndBackWithoutAFlip) {
  BodySolverConfig cfg;
  cfg.auto_tpose = false;
  BodySolver solver(cfg);
  const BodyDimensions& b = solver.dimensions();
  const HandOffset right = OffsetFor(ControllerModel::oculus_touch);
  const glm::vec3 axis = glm::normalize(right.forearm_in_device);
  const glm::vec3 device0(0.2f, 0.50f * b.height_m, -0.15f);
  BodyOutput out;
  const auto run = [&](int f, float roll_rad) {
    BodyInput in;
    in.t_ns = 1'000'000'000 + static_cast<std::int64_t>(f) * 11'111'111;
    in.head = {{glm::vec3(0.0f, b.head_joint_height_m + 0.09f, -0.08f), glm::quat(1, 0, 0, 0)}, true, false};
    in.left_hand = {{glm::vec3(-0.2f, device0.y, device0.z), glm::quat(1, 0, 0, 0)}, true, false};
    // Rolled about the wrist: device origin = wrist - R * wrist_in_device.
    const glm::quat r = glm::angleAxis(roll_rad, axis);
    in.right_hand = {{device0 + right.wrist_in_device_m - r * right.wrist_in_device_m, r}, true, false};
    EXPECT_TRUE(solver.Run(in, out));
    return out.joints_world[index(Bone::rightLowerArm)].orientation;
  };
  int f = 0;
  for (; f < 30; ++f) run(f, 0.0f);
  const glm::quat q_heading = HeadingRotation(solver.diagnostics().heading_rad);
  const glm::quat start = out.joints_world[index(Bone::rightLowerArm)].orientation;
  const float twist0 = BoneTwist(out, q_heading, Bone::rightLowerArm, Bone::rightHand);
  glm::quat last = start;
  float max_turn = 0.0f, peak = 0.0f;
  std::vector<int> sweep;
  for (int d = 2; d <= 260; d += 2) sweep.push_back(d);
  for (int d = 258; d >= 0; d -= 2) sweep.push_back(d);
  for (int d : sweep) {
    const glm::quat q = run(f++, static_cast<float>(d) * kDeg);
    max_turn = proprio::test::WorseOf(max_turn, 2.0f * std::acos(std::min(1.0f, std::fabs(glm::dot(q, last)))));
    last = q;
    peak = std::min(peak, BoneTwist(out, q_heading, Bone::rightLowerArm, Bone::rightHand) - twist0);
  }
  EXPECT_LT(max_turn, 2.0f * kDeg) << max_turn / kDeg << " deg in one frame";
  EXPECT_NEAR(peak / kDeg, -130.0f, 10.0f);
  EXPECT_LT(2.0f * std::acos(std::min(1.0f, std::fabs(glm::dot(last, start)))), 0.5f * kDeg)
      << "back at the start orientation, unwound";
}

}  // namespace
}  // namespace proprio::ik
