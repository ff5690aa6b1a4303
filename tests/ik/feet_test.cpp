// Feet: planted feet never slide, standing sway and crouching do not make steps, ankles
// never go through the floor, and walking steps the feet along with the body.
#include <array>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "proprio/ik/body_solver.hpp"
#include "marker_config.hpp"
#include "proprio_test/worst.hpp"

namespace proprio::ik {
namespace {

constexpr std::int64_t kFrameNs = 11'111'111;  // 90 Hz

BodyInput Frame(int f, const glm::vec3& head, const BodyDimensions& b) {
  BodyInput in;
  in.t_ns = 1'000'000'000 + f * kFrameNs;
  in.head = {{head, glm::quat(1, 0, 0, 0)}, true, false};
  const float hand_y = head.y - (b.head_joint_height_m - 0.48f * b.height_m);
  in.left_hand = {{head + glm::vec3(-0.2f, hand_y - head.y, 0.0f), glm::quat(1, 0, 0, 0)}, true, false};
  in.right_hand = {{head + glm::vec3(0.2f, hand_y - head.y, 0.0f), glm::quat(1, 0, 0, 0)}, true, false};
  return in;
}

struct FootTrack {
  glm::vec3 planted_at{0.0f};
  bool was_planted = false;
  float max_slide_m = 0.0f;
  int steps = 0;
  int planted_frames = 0;  // so "no steps, no slide" cannot come from a foot never planted
  void Update(bool planted, const glm::vec3& ankle) {
    planted_frames += planted ? 1 : 0;
    if (planted && was_planted) {
      max_slide_m = proprio::test::WorseOf(max_slide_m, glm::length(glm::vec2(ankle.x - planted_at.x, ankle.z - planted_at.z)));
    } else if (planted) {
      planted_at = ankle;
    } else if (was_planted) {
      ++steps;
    }
    was_planted = planted;
  }
};

TEST(Feet, SwayAndCrouchKeepFeetPlanted) {
  BodySolver solver(MarkerConfig());
  const BodyDimensions& b = solver.dimensions();
  BodyOutput out;
  FootTrack track[2];
  float min_ankle_y = 10.0f, max_knee_flex_proxy = 0.0f;
  for (int f = 0; f < 900; ++f) {  // 10 s
    const float t = static_cast<float>(f) / 90.0f;
    glm::vec3 head{0.03f * std::sin(1.3f * t), b.head_joint_height_m, 0.02f * std::sin(0.9f * t)};
    if (t > 4.0f && t < 8.0f) head.y -= 0.35f * b.height_m * std::sin(3.14159f * (t - 4.0f) / 4.0f);
    ASSERT_TRUE(solver.Run(Frame(f, head, b), out));
    for (int s = 0; s < 2; ++s) {
      const glm::vec3 ankle = out.joints_world[index(s == 0 ? Bone::leftFoot : Bone::rightFoot)].position_m;
      track[s].Update(solver.diagnostics().foot_planted[static_cast<std::size_t>(s)], ankle);
      min_ankle_y = std::min(min_ankle_y, ankle.y);
    }
    const glm::vec3 hip = out.joints_world[index(Bone::leftUpperLeg)].position_m;
    const glm::vec3 ankle = out.joints_world[index(Bone::leftFoot)].position_m;
    max_knee_flex_proxy = std::max(max_knee_flex_proxy, (b.thigh_m + b.shin_m) - glm::length(hip - ankle));
  }
  for (int s = 0; s < 2; ++s) {
    EXPECT_EQ(track[s].planted_frames, 900) << "side " << s << ": planted on every frame";
    EXPECT_EQ(track[s].steps, 0) << "side " << s;
    EXPECT_LT(track[s].max_slide_m, 1e-5f) << "side " << s;
  }
  EXPECT_GE(min_ankle_y, b.ankle_height_m - 1e-4f);
  EXPECT_GT(max_knee_flex_proxy, 0.2f) << "the crouch bends the knees";
}

TEST(Feet, WalkingStepsWithoutSlidingWhilePlanted) {
  BodySolver solver(MarkerConfig());
  const BodyDimensions& b = solver.dimensions();
  BodyOutput out;
  FootTrack track[2];
  glm::vec3 head{0.0f, b.head_joint_height_m, 0.0f};
  bool walked = false;
  for (int f = 0; f < 450; ++f) {  // 1 s still, then 4 s forward at 1 m/s
    const float t = static_cast<float>(f) / 90.0f;
    if (t > 1.0f) head.z -= 1.0f / 90.0f;
    head.x = 0.02f * std::sin(6.0f * t);
    ASSERT_TRUE(solver.Run(Frame(f, head, b), out));
    walked |= solver.diagnostics().gait == GaitState::walk;
    for (int s = 0; s < 2; ++s) {
      const glm::vec3 ankle = out.joints_world[index(s == 0 ? Bone::leftFoot : Bone::rightFoot)].position_m;
      track[s].Update(solver.diagnostics().foot_planted[static_cast<std::size_t>(s)], ankle);
      EXPECT_GE(ankle.y, b.ankle_height_m - 1e-4f);
    }
  }
  EXPECT_TRUE(walked);
  for (int s = 0; s < 2; ++s) {
    EXPECT_GE(track[s].steps, 3) << "side " << s;
    EXPECT_LT(track[s].max_slide_m, 1e-5f) << "side " << s;
  }
  // The feet came along: both within a stride of the pelvis at the end.
  const glm::vec3 pelvis = out.joints_world[index(Bone::hips)].position_m;
  for (Bone foot : {Bone::leftFoot, Bone::rightFoot}) {
    const glm::vec3 a = out.joints_world[index(foot)].position_m;
    EXPECT_LT(std::hypot(a.x - pelvis.x, a.z - pelvis.z), 0.6f);
  }
}

TEST(BodySolver, RejectsMissingHeadAndStaysFiniteWithoutHands) {
  BodySolver solver(MarkerConfig());
  BodyOutput out;
  BodyInput in;
  in.t_ns = 5;
  EXPECT_FALSE(solver.Validate(in));
  EXPECT_FALSE(solver.Run(in, out));
  in.head = {{glm::vec3(0.0f, 1.6f, 0.0f), glm::quat(1, 0, 0, 0)}, true, false};
  ASSERT_TRUE(solver.Run(in, out));  // hands invalid: arms hang
  for (const Pose& p : out.joints_world) {
    EXPECT_TRUE(std::isfinite(p.position_m.x + p.position_m.y + p.position_m.z));
  }
  EXPECT_NEAR(glm::length(out.joints_world[index(Bone::head)].position_m - in.head.pose.position_m), 0.0f, 1e-6f);
  EXPECT_EQ(out.joint_flags[index(Bone::leftHand)] & kJointTracked, 0u);
}

// A synthetic walker whose head bobs 4 cm at one minimum per step (period 0.55 s) while
// travelling at 1.2 m/s: after the first steps, each foot lifts on the frame after a head
// minimum (double support), the feet alternate, and they land ahead of the pelvis.
TEST(Feet, WalkingStepsFollowTheHeadBob) {
  BodySolver solver(MarkerConfig());
  const BodyDimensions& b = solver.dimensions();
  BodyOutput out;
  FootTrack track[2];
  constexpr float kPeriod = 0.55f, kSpeed = 1.2f;
  glm::vec3 head{0.0f, b.head_joint_height_m, 0.0f};
  int lifts_checked = 0, lifts_on_minimum = 0, last_lifted = -1, alternations = 0, lifts = 0;
  float min_land_ahead_m = 10.0f;
  std::array<bool, 2> was_planted{true, true};
  for (int f = 0; f < 540; ++f) {  // 1 s still, then 5 s of walking
    const float t = static_cast<float>(f) / 90.0f;
    const float tw = t - 1.0f;
    if (tw > 0.0f) head.z -= kSpeed / 90.0f;
    // Minima at tw = k * kPeriod (bob 4 cm peak to peak), lateral sway at half that rate.
    head.y = b.head_joint_height_m - (tw > 0.0f ? 0.02f + 0.02f * std::cos(6.2831853f * tw / kPeriod) : 0.0f);
    head.x = tw > 0.0f ? 0.02f * std::sin(3.14159265f * tw / kPeriod) : 0.0f;
    ASSERT_TRUE(solver.Run(Frame(f, head, b), out));
    const glm::vec3 pelvis = out.joints_world[index(Bone::hips)].position_m;
    for (std::size_t s = 0; s < 2; ++s) {
      const bool planted = solver.diagnostics().foot_planted[s];
      const glm::vec3 ankle = out.joints_world[index(s == 0 ? Bone::leftFoot : Bone::rightFoot)].position_m;
      track[s].Update(planted, ankle);
      EXPECT_GE(ankle.y, b.ankle_height_m - 1e-4f);
      if (was_planted[s] && !planted && tw > 2.0f) {  // a lift, once the period is known
        ++lifts_checked;
        const float since_min = std::fmod(tw, kPeriod);
        // Within ~6 frames of a minimum: the bob's detection lags it by ~4 frames (40 ms
        // low-pass), and a trailing leg at full stretch may lift just before it, where
        // the hips are lowest (an upright walker's pelvis stays under the neck).
        if (std::min(since_min, kPeriod - since_min) < 0.07f) ++lifts_on_minimum;
      }
      if (was_planted[s] && !planted) {
        ++lifts;
        if (last_lifted >= 0 && static_cast<int>(s) != last_lifted) ++alternations;
        last_lifted = static_cast<int>(s);
      }
      if (!was_planted[s] && planted && tw > 2.0f) min_land_ahead_m = std::min(min_land_ahead_m, pelvis.z - ankle.z);
      was_planted[s] = planted;
    }
  }
  ASSERT_GE(lifts_checked, 4);
  EXPECT_GE(lifts_on_minimum, lifts_checked - 1) << "steps start at the head's minima";
  EXPECT_GE(alternations, lifts - 2) << "the feet alternate";
  EXPECT_GT(min_land_ahead_m, 0.05f) << "a walking foot lands ahead of the pelvis";
  for (int s = 0; s < 2; ++s) EXPECT_LT(track[s].max_slide_m, 1e-5f) << "side " << s;
}

// Walking has no flight phase. A walker whose head does not bob (so the distance and reach
// rules time the steps): when the planted foot goes out of the leg's reach while the other
// swings past half-way, the swing lands first (where it is: it only drops) and then the
// planted one lifts. This held only for bob-timed walks before, so a turning walk (mocap
// walk-turn-left) had both feet in the air in a quarter of its frames.
TEST(Feet, WalkWithoutHeadBobNeverLiftsBothFeet) {
  FootStepper stepper;
  StepperInput in;
  StepperOutput out;
  constexpr float kSpeed = 1.0f;
  in.leg_length_m = 0.85f;
  int swinging = -1;
  bool checked = false;
  for (int f = 0; f < 360 && !checked; ++f) {  // 1 s still, then walking at 1 m/s
    const float tw = static_cast<float>(f) / 90.0f - 1.0f;
    in.t_ns = 1'000'000'000 + f * kFrameNs;
    in.balance_m = {0.0f, 0.0f, tw > 0.0f ? -kSpeed * tw : 0.0f};
    in.velocity_mps = {0.0f, 0.0f, tw > 0.0f ? -kSpeed : 0.0f};
    for (std::size_t s = 0; s < 2; ++s) in.hip_m[s] = in.balance_m + glm::vec3(s == 0 ? -0.09f : 0.09f, 0.80f, 0.0f);
    if (swinging >= 0 && stepper.feet()[static_cast<std::size_t>(swinging)].phase > 0.6f) {
      // The planted leg's hip jumps out of its reach (0.9 m ahead of its ankle).
      const std::size_t planted = 1 - static_cast<std::size_t>(swinging);
      in.hip_m[planted] = stepper.feet()[planted].ankle_m + glm::vec3(0.0f, 0.80f, -0.9f);
      ASSERT_TRUE(stepper.Run(in, out));
      ASSERT_EQ(out.gait, GaitState::walk);
      EXPECT_TRUE(out.planted[static_cast<std::size_t>(swinging)]) << "the late swing lands first";
      EXPECT_FALSE(out.planted[planted]) << "then the out-of-reach foot lifts";
      EXPECT_NEAR(out.ankle_m[static_cast<std::size_t>(swinging)].y, in.ankle_height_m, 1e-6f) << "on the floor";
      checked = true;
      break;
    }
    ASSERT_TRUE(stepper.Run(in, out));
    EXPECT_TRUE(out.planted[0] || out.planted[1]) << "frame " << f << ": both feet in the air";
    if (swinging < 0 && tw > 0.5f && out.planted[0] != out.planted[1]) swinging = out.planted[0] ? 1 : 0;
  }
  EXPECT_TRUE(checked) << "the walk never had a swing past half-way";
}

// A fast walker whose head does not bob (mocap cmu_007_01, +-3 mm) is stepped in the phase of
// the arm swing: (right - left wrist) along the travel follows (left - right foot). The same
// walk with the arm swing shifted by half a cycle must swap the feet's phase too; before,
// the steps ignored the arms, so at most one of the two walks could match its arms.
float ArmFootCorrelation(float arm_phase_rad, const StepperParams& params = {}) {
  FootStepper stepper(params);
  StepperInput in;
  StepperOutput out;
  constexpr float kSpeed = 1.6f, kStepPeriod = 0.55f;
  in.leg_length_m = 0.85f;
  in.wrists_valid = true;
  FootTrack track[2];
  double sa = 0, sf = 0, saa = 0, sff = 0, saf = 0;
  int n = 0;
  for (int f = 0; f < 450; ++f) {  // 5 s at 90 Hz, walking towards -z from the start
    const float t = static_cast<float>(f) / 90.0f;
    in.t_ns = 1'000'000'000 + f * kFrameNs;
    in.balance_m = {0.0f, 0.0f, -kSpeed * t};
    in.velocity_mps = {0.0f, 0.0f, -kSpeed};
    for (std::size_t s = 0; s < 2; ++s) in.hip_m[s] = in.balance_m + glm::vec3(s == 0 ? -0.09f : 0.09f, 0.80f, 0.0f);
    // Right wrist forward (towards -z) by `arm` while the left one is back by as much.
    const float arm = 0.2f * std::sin(3.14159265f * t / kStepPeriod + arm_phase_rad);
    in.wrist_m[0] = in.balance_m + glm::vec3(-0.2f, 0.9f, arm);
    in.wrist_m[1] = in.balance_m + glm::vec3(0.2f, 0.9f, -arm);
    if (!stepper.Run(in, out)) return -2.0f;
    for (std::size_t s = 0; s < 2; ++s) track[s].Update(out.planted[s], out.ankle_m[s]);
    if (t < 1.5f) continue;  // let the clock settle
    const double a = 2.0 * arm;                                        // (right - left wrist) along -z
    const double sep = -(out.ankle_m[0].z - out.ankle_m[1].z);         // (left - right foot) along -z
    sa += a; sf += sep; saa += a * a; sff += sep * sep; saf += a * sep; ++n;
  }
  EXPECT_LT(std::max(track[0].max_slide_m, track[1].max_slide_m), 1e-4f) << "planted feet never slide";
  EXPECT_GE(track[0].steps + track[1].steps, 7) << "the walker steps (one step per 0.55 s)";
  const double cov = saf / n - (sa / n) * (sf / n);
  return static_cast<float>(cov / std::sqrt((saa / n - sa * sa / n / n) * (sff / n - sf * sf / n / n)));
}

TEST(Feet, FastWalkWithoutHeadBobStepsInThePhaseOfTheArmSwing) {
  const float r0 = ArmFootCorrelation(0.0f);
  const float r1 = ArmFootCorrelation(3.14159265f);
  std::printf("arm-foot correlation: %.2f, arms shifted by half a cycle: %.2f\n", static_cast<double>(r0), static_cast<double>(r1));
  EXPECT_GT(r0, 0.5f);
  EXPECT_GT(r1, 0.5f) << "the feet follow the arms, not a fixed rhythm";
  StepperParams no_arm_clock;  // the old stepping: the distance and reach rules alone
  no_arm_clock.arm_clock_speed_mps = 100.0f;
  const float old0 = ArmFootCorrelation(0.0f, no_arm_clock);
  const float old1 = ArmFootCorrelation(3.14159265f, no_arm_clock);
  std::printf("without the arm clock: %.2f / %.2f\n", static_cast<double>(old0), static_cast<double>(old1));
  EXPECT_LT(std::min(old0, old1), 0.5f) << "the test must tell the arm clock from a lucky rhythm";
}

// A walking swing leaves the floor already moving (the actor's toe-off comes before our lift)
// and from the height its raised heel left at; the old smoothstep swing started at rest and
// on the floor, so the first swing frame barely moved and dropped by the heel's lift.
TEST(Feet, WalkingSwingLeavesMovingFromItsRaisedHeel) {
  FootStepper stepper;
  StepperInput in;
  StepperOutput out;
  constexpr float kSpeed = 1.0f;
  in.leg_length_m = 0.85f;  // hips 0.95 m up: every planted heel is raised >= 2 cm
  std::array<glm::vec3, 2> from{}, first{};
  std::array<int, 2> frames_in_swing{-1, -1};
  int checked = 0;
  bool prev_planted[2] = {true, true};
  for (int f = 0; f < 360; ++f) {  // 1 s still, then walking at 1 m/s towards -z
    const float tw = static_cast<float>(f) / 90.0f - 1.0f;
    in.t_ns = 1'000'000'000 + f * kFrameNs;
    in.balance_m = {0.0f, 0.0f, tw > 0.0f ? -kSpeed * tw : 0.0f};
    in.velocity_mps = {0.0f, 0.0f, tw > 0.0f ? -kSpeed : 0.0f};
    for (std::size_t s = 0; s < 2; ++s) in.hip_m[s] = in.balance_m + glm::vec3(s == 0 ? -0.09f : 0.09f, 0.95f, 0.0f);
    ASSERT_TRUE(stepper.Run(in, out));
    for (std::size_t s = 0; s < 2; ++s) {
      if (prev_planted[s] && !out.planted[s]) {  // the lift frame: still where it stood
        from[s] = out.ankle_m[s];
        frames_in_swing[s] = out.gait == GaitState::walk ? 0 : -1;
      } else if (!out.planted[s] && frames_in_swing[s] >= 0 && ++frames_in_swing[s] == 1) {
        first[s] = out.ankle_m[s];
      } else if (out.planted[s] && !prev_planted[s] && frames_in_swing[s] >= 1) {
        const float stride_m = glm::length(glm::vec2(out.ankle_m[s].x - from[s].x, out.ankle_m[s].z - from[s].z));
        if (stride_m > 0.2f) {
          const float moved_m = glm::length(glm::vec2(first[s].x - from[s].x, first[s].z - from[s].z));
          EXPECT_GT(from[s].y, in.ankle_height_m + 0.015f) << "the heel was raised";
          EXPECT_GT(first[s].y, from[s].y - 1e-3f) << "the swing does not drop off the raised heel";
          // smoothstep: ~0.2 % of the stride in the first frame; launched: ~3 %.
          EXPECT_GT(moved_m, 0.01f * stride_m) << "the foot leaves already moving";
          ++checked;
        }
        frames_in_swing[s] = -1;
      }
      prev_planted[s] = out.planted[s];
    }
  }
  EXPECT_GE(checked, 3) << "the walk had too few walking swings";
}

// A walker's head bobs a few cm each step; that comes from the legs, not from bending, so
// the pelvis stays under the neck instead of dropping back over the lagging feet.
float MaxPelvisLagWhileWalking(const BodySolverConfig& cfg) {
  BodySolver solver(cfg);
  const BodyDimensions& b = solver.dimensions();
  BodyOutput out;
  constexpr float kPeriod = 0.55f, kSpeed = 1.2f;
  glm::vec3 head{0.0f, b.head_joint_height_m, 0.0f};
  float max_lag_m = 0.0f;
  for (int f = 0; f < 450; ++f) {  // 1 s still, then 4 s of walking
    const float tw = static_cast<float>(f) / 90.0f - 1.0f;
    if (tw > 0.0f) head.z -= kSpeed / 90.0f;
    head.y = b.head_joint_height_m - (tw > 0.0f ? 0.025f + 0.025f * std::cos(6.2831853f * tw / kPeriod) : 0.0f);
    EXPECT_TRUE(solver.Run(Frame(f, head, b), out));
    const glm::vec3 pelvis = out.joints_world[index(Bone::hips)].position_m;
    const glm::vec3 neck = out.joints_world[index(Bone::neck)].position_m;
    if (tw > 1.0f) max_lag_m = proprio::test::WorseOf(max_lag_m, pelvis.z - neck.z);  // walking towards -z
  }
  return max_lag_m;
}

TEST(Feet, WalkingBobDoesNotBendTheBody) {
  BodySolverConfig off = MarkerConfig();
  off.walk_upright_max_drop = 0.0f;  // the old rule: a lower neck means a bent trunk
  const float lag_m = MaxPelvisLagWhileWalking(MarkerConfig());
  const float lag_off_m = MaxPelvisLagWhileWalking(off);
  EXPECT_LT(lag_m, 0.03f) << "the pelvis stays under the neck of an upright walker";
  EXPECT_GT(lag_off_m, lag_m + 0.03f) << "without the rule the bob bends the body (the test's contrast)";
}

// A swing slower than the step period (0.675 s against 0.55 s) would still be in the air at
// the next head minimum, the double support: there it lands within bob_land_s, on its spot,
// so the trailing foot goes on time. Without the rule every swing runs its full length.
// The stepper alone: a body travelling at 1.2 m/s with a 4 cm head bob, no reach limit.
float LongestBobSwing(const StepperParams& params, float* max_slide_m) {
  FootStepper stepper(params);
  StepperInput in;
  StepperOutput out;
  constexpr float kPeriod = 0.55f, kSpeed = 1.2f;
  FootTrack track[2];
  std::array<int, 2> lifted_at{-1, -1};
  int longest = 0;
  for (int f = 0; f < 540; ++f) {
    const float tw = static_cast<float>(f) / 90.0f - 1.0f;
    in.t_ns = 1'000'000'000 + f * kFrameNs;
    in.balance_m = {0.0f, 0.0f, tw > 0.0f ? -kSpeed * tw : 0.0f};
    in.velocity_mps = {0.0f, 0.0f, tw > 0.0f ? -kSpeed : 0.0f};
    in.head_height_m = 1.6f - (tw > 0.0f ? 0.02f + 0.02f * std::cos(6.2831853f * tw / kPeriod) : 0.0f);
    EXPECT_TRUE(stepper.Run(in, out));
    for (std::size_t s = 0; s < 2; ++s) {
      track[s].Update(out.planted[s], out.ankle_m[s]);
      if (!out.planted[s] && lifted_at[s] < 0) lifted_at[s] = f;
      if (out.planted[s] && lifted_at[s] >= 0) {
        if (tw > 2.0f) longest = std::max(longest, f - lifted_at[s]);
        lifted_at[s] = -1;
      }
    }
  }
  *max_slide_m = std::max(track[0].max_slide_m, track[1].max_slide_m);
  return static_cast<float>(longest) / 90.0f;
}

TEST(Feet, LateSwingLandsAtTheHeadMinimum) {
  StepperParams slow;
  slow.swing_share_of_period = 1.4f;  // clamped to 1.5 x swing_time_s = 0.675 s
  StepperParams off = slow;
  off.bob_land_phase = 2.0f;  // a swing never counts as late
  float slide_m = 1.0f, slide_off_m = 1.0f;
  const float longest_s = LongestBobSwing(slow, &slide_m);
  const float longest_off_s = LongestBobSwing(off, &slide_off_m);
  EXPECT_GT(longest_s, 0.0f) << "the walker steps (no swing at all would pass the bound below)";
  EXPECT_LT(longest_s, 0.55f + 0.09f) << "a late swing is set down soon after the next minimum";
  EXPECT_GT(longest_off_s, 0.66f) << "without the rule the swing runs its full 0.675 s (the contrast)";
  EXPECT_LT(slide_m, 1e-5f) << "landing early still lands on the spot: no slide";
}

// Standing, the upper body sways over hips that stay nearer where the user stands (mocap:
// the pelvis keeps over the feet); without the hold the hips follow the neck one to one.
float HipSwayShare(const BodySolverConfig& cfg) {
  BodySolver solver(cfg);
  const BodyDimensions& b = solver.dimensions();
  BodyOutput out;
  float neck_lo = 1.0f, neck_hi = -1.0f, hip_lo = 1.0f, hip_hi = -1.0f;
  for (int f = 0; f < 1800; ++f) {  // 20 s of a slow 5 cm side-to-side sway
    const float t = static_cast<float>(f) / 90.0f;
    const glm::vec3 head{0.05f * std::sin(0.8f * t), b.head_joint_height_m, 0.0f};
    EXPECT_TRUE(solver.Run(Frame(f, head, b), out));
    if (t < 8.0f) continue;
    const float neck_x = out.joints_world[index(Bone::neck)].position_m.x;
    const float hip_x = out.joints_world[index(Bone::hips)].position_m.x;
    neck_lo = std::min(neck_lo, neck_x);
    neck_hi = std::max(neck_hi, neck_x);
    hip_lo = std::min(hip_lo, hip_x);
    hip_hi = std::max(hip_hi, hip_x);
  }
  return (hip_hi - hip_lo) / std::max(neck_hi - neck_lo, 1e-4f);
}

TEST(Feet, StandingSwayMovesTheHipsLessThanTheNeck) {
  BodySolverConfig off = MarkerConfig();
  off.stance_hold_share = 0.0f;
  const float share = HipSwayShare(MarkerConfig());
  EXPECT_LT(share, 0.75f) << "the hips stay nearer where the user stands";
  EXPECT_GT(share, 0.3f) << "but they do follow the sway";
  EXPECT_GT(HipSwayShare(off), 0.9f) << "without the hold they follow the neck (the test's contrast)";
}

// The knee bends towards the foot's direction: in a straight squat each knee comes forward
// of the hip-ankle line and stays in the foot's plane (no sideways splay by default).
std::array<glm::vec3, 2> KneeOffsetsInASquat(const BodySolverConfig& cfg) {
  BodySolver solver(cfg);
  const BodyDimensions& b = solver.dimensions();
  BodyOutput out;
  for (int f = 0; f < 180; ++f) {  // 1 s standing, 1 s sinking 0.3 m
    const float t = static_cast<float>(f) / 90.0f;
    const float drop = t < 1.0f ? 0.0f : 0.3f * std::min(t - 1.0f, 1.0f);
    EXPECT_TRUE(solver.Run(Frame(f, {0.0f, b.head_joint_height_m - drop, 0.0f}, b), out));
  }
  std::array<glm::vec3, 2> offsets{};
  for (std::size_t s = 0; s < 2; ++s) {
    const std::size_t o = s * 4;
    const glm::vec3 hip = out.joints_world[index(Bone::leftUpperLeg) + o].position_m;
    const glm::vec3 knee = out.joints_world[index(Bone::leftLowerLeg) + o].position_m;
    const glm::vec3 ankle = out.joints_world[index(Bone::leftFoot) + o].position_m;
    const glm::vec3 axis = glm::normalize(ankle - hip);
    offsets[s] = (knee - hip) - axis * glm::dot(knee - hip, axis);  // off the hip-ankle line
  }
  return offsets;
}

TEST(Feet, KneeBendsAlongTheFoot) {
  const auto off = KneeOffsetsInASquat(MarkerConfig());
  BodySolverConfig splay = MarkerConfig();
  splay.knee_out_share = 0.15f;  // the old default
  const auto off_splay = KneeOffsetsInASquat(splay);
  for (std::size_t s = 0; s < 2; ++s) {
    const float outward = s == 0 ? -1.0f : 1.0f;
    EXPECT_LT(off[s].z, -0.05f) << "side " << s << ": the knee comes forward (-z) in a squat";
    EXPECT_LT(std::fabs(off[s].x), 0.01f) << "side " << s << ": and does not splay sideways";
    EXPECT_GT(outward * off_splay[s].x, 0.01f) << "side " << s << ": an outward pole splays it (the contrast)";
  }
}

}  // namespace
}  // namespace proprio::ik
