// T-pose calibration on synthetic users of 1.5 m and 2.0 m with short and long arms: the
// pose is detected after ~1 s held still, height and span come out right, the arms scale
// equally, the recalibration is reported and manual values override. (Saving and loading a
// profile is tested in tests/daemon_control/profile_file_test.cpp, not here.)
// The BodySolver-level cases use the default configuration and place the headset where a
// real one is on such a user (eyes at the anthropometric eye height, the device's origin in
// front of them), not at the head joint.
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "proprio/ik/body_solver.hpp"
#include "proprio/ik/skeleton.hpp"
#include "proprio/ik/tpose_calibration.hpp"

namespace proprio::ik {
namespace {

constexpr std::int64_t kFrameNs = 11'111'111;  // 90 Hz

struct User {
  float height_m;
  float span_over_height;  // wrist-to-wrist T-pose span / stature
};

// One T-pose frame of a user (tiny deterministic tremor of +-2 mm).
TPoseInput TPose(const User& u, int frame) {
  const float h = u.height_m;
  const float tremor = 0.002f * std::sin(0.7f * static_cast<float>(frame));
  TPoseInput in;
  in.t_ns = 1'000'000'000 + frame * kFrameNs;
  in.head_joint_m = {0.0f, kHeadJointOverStature * h + tremor, 0.0f};
  in.stature_m = StatureFromEyeHeight(kEyeOverStature * h + tremor);
  const float shoulder_y = 0.821f * h;
  const float half = 0.5f * u.span_over_height * h;
  in.left_wrist_m = {-half, shoulder_y + tremor, 0.02f};
  in.right_wrist_m = {half, shoulder_y - tremor, 0.02f};
  in.valid = true;
  return in;
}

class TPoseUsers : public ::testing::TestWithParam<User> {};

TEST_P(TPoseUsers, DetectsAfterAboutOneSecondAndMeasures) {
  const User u = GetParam();
  TPoseDetector det;
  int fired_at = -1, fired_count = 0;
  CalibrationEvent ev, fired;
  for (int f = 0; f < 180; ++f) {  // 2 s
    ASSERT_TRUE(det.Run(TPose(u, f), ev));
    if (ev.calibrated) {
      ++fired_count;
      fired_at = f;
      fired = ev;
    }
  }
  ASSERT_EQ(fired_count, 1) << "a held T-pose calibrates once";
  EXPECT_NEAR(static_cast<float>(fired_at) * 1e-9f * kFrameNs, 1.0f, 0.05f);
  EXPECT_NEAR(fired.height_m, u.height_m, 0.005f);
  EXPECT_NEAR(fired.wrist_span_m, u.span_over_height * u.height_m, 0.005f);

  // Scale by height, then both arm segments equally to the measured span.
  const BodyDimensions nominal = MakeBodyDimensions(fired.height_m, -1.0f);
  const BodyDimensions b = MakeBodyDimensions(fired.height_m, fired.wrist_span_m);
  EXPECT_NEAR(WristSpan(b), fired.wrist_span_m, 1e-3f);
  EXPECT_NEAR(b.upper_arm_m / b.forearm_m, nominal.upper_arm_m / nominal.forearm_m, 1e-4f);
  EXPECT_NEAR(b.pelvis_height_m / b.height_m, nominal.pelvis_height_m / nominal.height_m, 1e-5f);
  EXPECT_NEAR(b.head_joint_height_m, kHeadJointOverStature * u.height_m, 0.005f);
  if (u.span_over_height > 0.8f) {
    EXPECT_GT(b.upper_arm_m, nominal.upper_arm_m);
  } else {
    EXPECT_LT(b.upper_arm_m, nominal.upper_arm_m);
  }
}

INSTANTIATE_TEST_SUITE_P(Synthetic, TPoseUsers,
                         ::testing::Values(User{1.5f, 0.70f}, User{1.5f, 0.90f}, User{2.0f, 0.70f},
                                           User{2.0f, 0.90f}));

TEST(TPoseDetector, IgnoresHangingArmsAndMovingArms) {
  TPoseDetector det;
  CalibrationEvent ev;
  for (int f = 0; f < 300; ++f) {
    TPoseInput in = TPose({1.75f, 0.8f}, f);
    in.left_wrist_m = {-0.2f, 0.85f, 0.0f};  // hanging
    in.right_wrist_m = {0.2f, 0.85f, 0.0f};
    ASSERT_TRUE(det.Run(in, ev));
    EXPECT_FALSE(ev.calibrated);
  }
  for (int f = 0; f < 300; ++f) {
    TPoseInput in = TPose({1.75f, 0.8f}, f);
    const float wave = 0.06f * std::sin(static_cast<float>(f) * 0.2f);  // arms flapping
    in.left_wrist_m.y += wave;
    in.right_wrist_m.y -= wave;
    ASSERT_TRUE(det.Run(in, ev));
    EXPECT_FALSE(ev.calibrated) << f;
  }
}

TEST(BodySolverCalibration, RecalibrationIsReportedNotSilent) {
  BodySolverConfig cfg;
  cfg.head = HeadJointAt(glm::vec3(0.0f));
  cfg.right_hand = OffsetFor(ControllerModel::wrist_marker);
  cfg.left_hand = Mirrored(cfg.right_hand);
  BodySolver solver(cfg);
  const std::uint32_t gen0 = solver.profile().generation;
  BodyOutput out;
  int reported = 0;
  for (int f = 0; f < 150; ++f) {
    const TPoseInput tp = TPose({1.9f, 0.85f}, f);
    BodyInput in;
    in.t_ns = tp.t_ns;
    in.head = {{tp.head_joint_m, glm::quat(1, 0, 0, 0)}, true, false};
    in.left_hand = {{tp.left_wrist_m, glm::quat(1, 0, 0, 0)}, true, false};
    in.right_hand = {{tp.right_wrist_m, glm::quat(1, 0, 0, 0)}, true, false};
    ASSERT_TRUE(solver.Run(in, out));
    if (solver.diagnostics().calibration.calibrated) ++reported;
  }
  EXPECT_EQ(reported, 1);
  EXPECT_EQ(out.calibration.generation, gen0 + 1);
  EXPECT_NEAR(out.calibration.height_m, 1.9f, 0.01f);
  EXPECT_NEAR(out.calibration.arm_span_m, 0.85f * 1.9f, 0.01f);
  EXPECT_GT(out.calibration.calibrated_at_ns, 0);
}

// A user standing in a T-pose as the devices see them. Eyes at 0.936 of stature (Drillis &
// Contini, Winter fig. 4.1; survey tables give 0.931-0.937), written out here rather than
// taken from the solver's constants; the head pitched down a little, as people look ahead
// and slightly down; controllers aimed along the arms, placed so the wrists (through the
// configuration's own hand offsets) are `span_over_height` x stature apart.
struct RealUser {
  float height_m;
  float span_over_height;
  glm::vec3 eyes_in_device_m;  // the headset's origin -> eyes (device frame)
};

BodyInput RealTPose(const RealUser& u, const BodySolverConfig& cfg, int frame) {
  const float h = u.height_m;
  const float tremor = 0.002f * std::sin(0.7f * static_cast<float>(frame));
  const glm::vec3 eyes{0.01f, 0.936f * h + tremor, -0.02f};
  const glm::quat q_head = glm::angleAxis(-0.15f, glm::vec3(1.0f, 0.0f, 0.0f));  // ~9 deg down
  BodyInput in;
  in.t_ns = 1'000'000'000 + frame * kFrameNs;
  in.head = {{eyes - q_head * u.eyes_in_device_m, q_head}, true, false};
  const float wrist_y = 0.82f * h;  // shoulder height (D&C 0.818 H)
  const float half = 0.5f * u.span_over_height * h;
  // Right controller aimed outwards (+x): its back (+z) points at the body.
  const glm::quat q_right = glm::angleAxis(-1.5707963f, glm::vec3(0.0f, 1.0f, 0.0f));
  const glm::quat q_left = glm::angleAxis(1.5707963f, glm::vec3(0.0f, 1.0f, 0.0f));
  const glm::vec3 right_wrist{half, wrist_y - tremor, 0.0f};
  const glm::vec3 left_wrist{-half, wrist_y + tremor, 0.0f};
  in.right_hand = {{right_wrist - q_right * cfg.right_hand.wrist_in_device_m, q_right}, true, false};
  in.left_hand = {{left_wrist - q_left * cfg.left_hand.wrist_in_device_m, q_left}, true, false};
  return in;
}

class RealHeadsetUsers : public ::testing::TestWithParam<RealUser> {};

TEST_P(RealHeadsetUsers, DefaultConfigCalibratesHeightAndSpan) {
  const RealUser u = GetParam();
  BodySolverConfig cfg;  // default offsets: a headset reporting its eyes' midpoint
  cfg.head.eyes_in_device_m = u.eyes_in_device_m;
  BodySolver solver(cfg);
  BodyOutput out;
  int reported = 0;
  for (int f = 0; f < 150; ++f) {
    ASSERT_TRUE(solver.Run(RealTPose(u, cfg, f), out));
    if (solver.diagnostics().calibration.calibrated) ++reported;
  }
  ASSERT_EQ(reported, 1) << "the held T-pose was not detected (or detected twice)";
  EXPECT_NEAR(out.calibration.height_m, u.height_m, 0.01f);
  EXPECT_NEAR(out.calibration.arm_span_m, u.span_over_height * u.height_m, 0.01f);
  // The skull base then hangs where the skeleton puts it, below the eyes (head level).
  const BodyDimensions& b = solver.dimensions();
  const glm::vec3 head_joint = out.joints_world[index(Bone::head)].position_m;
  const float pitch_lift_m = b.eyes_ahead_of_head_joint_m * std::sin(0.15f);  // head pitched down
  EXPECT_NEAR(head_joint.y - pitch_lift_m, kHeadJointOverStature * u.height_m, 0.01f);
}

INSTANTIATE_TEST_SUITE_P(
    HeadsetOrigins, RealHeadsetUsers,
    ::testing::Values(RealUser{1.5f, 0.70f, OffsetFor(HeadsetOrigin::eye_midpoint).eyes_in_device_m},
                      RealUser{1.5f, 0.90f, OffsetFor(HeadsetOrigin::eye_midpoint).eyes_in_device_m},
                      RealUser{2.0f, 0.70f, OffsetFor(HeadsetOrigin::eye_midpoint).eyes_in_device_m},
                      RealUser{2.0f, 0.90f, OffsetFor(HeadsetOrigin::eye_midpoint).eyes_in_device_m},
                      RealUser{1.5f, 0.90f, OffsetFor(HeadsetOrigin::valve_index).eyes_in_device_m},
                      RealUser{2.0f, 0.70f, OffsetFor(HeadsetOrigin::htc_vive).eyes_in_device_m}),
    [](const ::testing::TestParamInfo<RealUser>& p) {
      const RealUser& u = p.param;
      return "H" + std::to_string(std::lround(100.0f * u.height_m)) + "_span" +
             std::to_string(std::lround(100.0f * u.span_over_height)) + "_origin" +
             std::to_string(std::lround(1000.0f * u.eyes_in_device_m.z)) + "mm";
    });

// Stature comes from the eyes, not from the modelled body: the same headset height gives
// the same stature whatever body was in use before, and the device origin's offset counts.
TEST(HeadOffset, StatureFromTheEyesNotFromTheCurrentBody) {
  const Pose level{{0.0f, 1.638f, 0.0f}, glm::quat(1, 0, 0, 0)};
  EXPECT_NEAR(StatureFromHeadset(level, OffsetFor(HeadsetOrigin::eye_midpoint)), 1.75f, 1e-4f);
  // An Index origin 1.09 cm in front of the eyes, head pitched 30 deg down: the eyes sit
  // 1.09 sin 30 = 0.55 cm above the origin.
  const glm::quat down = glm::angleAxis(-0.5235988f, glm::vec3(1.0f, 0.0f, 0.0f));
  const Pose pitched{{0.0f, 1.638f - 0.01092f * 0.5f, 0.0f}, down};
  EXPECT_NEAR(StatureFromHeadset(pitched, OffsetFor(HeadsetOrigin::valve_index)), 1.75f, 1e-4f);
  // The eyes -> skull-base offset scales with stature (4.5 cm down at 1.75 m, 3.9 at 1.5).
  const HeadOffset eyes = OffsetFor(HeadsetOrigin::eye_midpoint);
  EXPECT_NEAR(HeadJointInDevice(eyes, MakeBodyDimensions(1.75f, -1.0f)).y, -0.026f * 1.75f, 1e-4f);
  EXPECT_NEAR(HeadJointInDevice(eyes, MakeBodyDimensions(1.5f, -1.0f)).y, -0.026f * 1.5f, 1e-4f);
  EXPECT_GT(HeadJointInDevice(eyes, MakeBodyDimensions(1.75f, -1.0f)).z, 0.0f) << "skull base behind the eyes";
  // A mocap head marker is the joint itself.
  const Pose marker{{0.0f, 1.5925f, 0.0f}, glm::quat(1, 0, 0, 0)};
  EXPECT_NEAR(StatureFromHeadset(marker, HeadJointAt(glm::vec3(0.0f))), 1.75f, 1e-4f);
}

TEST(BodyProfile, ManualValuesOverrideMeasuredOnes) {
  BodyProfile p;
  EXPECT_FLOAT_EQ(p.height_m(), 1.75f);      // nothing measured: the default stature
  EXPECT_FLOAT_EQ(p.wrist_span_m(), 0.0f);   // 0: the span follows from the height
  p.measured_height_m = 1.62f;
  p.measured_wrist_span_m = 1.30f;
  EXPECT_FLOAT_EQ(p.height_m(), 1.62f);
  EXPECT_FLOAT_EQ(p.wrist_span_m(), 1.30f);
  p.manual_height_m = 1.80f;
  EXPECT_FLOAT_EQ(p.height_m(), 1.80f);  // manual wins
  EXPECT_FLOAT_EQ(p.wrist_span_m(), 1.30f);
  p.manual_wrist_span_m = 1.45f;
  EXPECT_FLOAT_EQ(p.wrist_span_m(), 1.45f);
}

}  // namespace
}  // namespace proprio::ik
