// The step state machine (idle, step, walk): a turn in place past the turn threshold steps a
// foot (below it none does), the balance point leaving the support radius steps one, and the
// reported gait is `step` while a single step is in the air, `idle` after, `walk` while walking.
#include <array>
#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "proprio/ik/body_solver.hpp"
#include "marker_config.hpp"
#include "proprio/ik/bone_frames.hpp"
#include "proprio/ik/foot_stepper.hpp"
#include "proprio_test/worst.hpp"

namespace proprio::ik {
namespace {

constexpr std::int64_t kFrameNs = 11'111'111;  // 90 Hz
constexpr float kDeg = 3.14159265f / 180.0f;

struct Lifts {
  int count = 0;
  std::array<bool, 2> was{true, true};
  void Update(const std::array<bool, 2>& planted) {
    for (std::size_t s = 0; s < 2; ++s) {
      if (was[s] && !planted[s]) ++count;
      was[s] = planted[s];
    }
  }
};

// The stepper alone, standing still at the origin while the heading turns to `turn_rad` over
// 1 s and holds for 2 s. The feet's spots turn with the heading, but by less than the 14 cm
// distance threshold (a 60 deg turn moves a spot 11 cm), so only the turn rule can step.
// `gaits` counts the frames reported per GaitState; `bad_gait` the frames whose state
// disagrees with the feet (a foot in the air must be `step`, both down after the landing `idle`).
struct TurnResult {
  int lifts = 0;
  std::array<int, 3> gaits{};
  int bad_gait = 0;
  float final_foot_turn_rad = 0.0f;  // the larger |heading - foot yaw| at the end
};

TurnResult TurnInPlace(float turn_rad, const StepperParams& params = {}) {
  FootStepper stepper(params);
  StepperInput in;
  StepperOutput out;
  in.leg_length_m = 0.85f;
  TurnResult r;
  Lifts lifts;
  bool was_swinging = false;
  for (int f = 0; f < 270; ++f) {
    const float t = static_cast<float>(f) / 90.0f;
    in.t_ns = 1'000'000'000 + f * kFrameNs;
    in.heading_rad = turn_rad * std::clamp(t - 0.5f, 0.0f, 1.0f);
    const glm::vec3 right{std::cos(in.heading_rad), 0.0f, -std::sin(in.heading_rad)};
    for (std::size_t s = 0; s < 2; ++s) in.hip_m[s] = glm::vec3(0.0f, 0.80f, 0.0f) + right * (s == 0 ? -0.09f : 0.09f);
    EXPECT_TRUE(stepper.Run(in, out));
    lifts.Update(out.planted);
    ++r.gaits[static_cast<std::size_t>(out.gait)];
    const bool swinging = !out.planted[0] || !out.planted[1];
    // A swing, or the frame it lands on, is a step; otherwise idle (no travel: never walk).
    const GaitState want = swinging || was_swinging ? GaitState::step : GaitState::idle;
    if (out.gait != want) ++r.bad_gait;
    was_swinging = swinging;
  }
  r.lifts = lifts.count;
  for (std::size_t s = 0; s < 2; ++s) {
    r.final_foot_turn_rad = std::max(r.final_foot_turn_rad, std::fabs(WrapPi(in.heading_rad - out.foot_yaw_rad[s])));
  }
  return r;
}

TEST(StepStates, TurnInPlacePastTheThresholdSteps) {
  const StepperParams p;
  ASSERT_NEAR(p.turn_threshold_rad, 0.9f, 1e-6f) << "the test's angles bracket ~52 deg";
  const TurnResult below = TurnInPlace(45.0f * kDeg);
  EXPECT_EQ(below.lifts, 0) << "a 45 deg turn is below the threshold: the feet stay";
  EXPECT_EQ(below.gaits[static_cast<std::size_t>(GaitState::step)], 0);
  const TurnResult past = TurnInPlace(60.0f * kDeg);
  EXPECT_GE(past.lifts, 1) << "a 60 deg turn steps";
  EXPECT_LT(past.final_foot_turn_rad, p.turn_threshold_rad) << "and the feet end facing the body";
  StepperParams no_turn_rule;
  no_turn_rule.turn_threshold_rad = 10.0f;
  EXPECT_EQ(TurnInPlace(60.0f * kDeg, no_turn_rule).lifts, 0)
      << "without the turn rule the same turn does not step (the distance rule stays quiet)";
}

// One step (a turn in place): `step` on every frame a foot is in the air (and the landing
// frame), `idle` before and after; never `walk` without travel.
TEST(StepStates, SingleStepReportsStepThenIdle) {
  const TurnResult r = TurnInPlace(60.0f * kDeg);
  ASSERT_GE(r.lifts, 1);
  EXPECT_EQ(r.bad_gait, 0);
  EXPECT_GT(r.gaits[static_cast<std::size_t>(GaitState::step)], 10) << "a 0.45 s swing is ~40 frames of `step`";
  EXPECT_GT(r.gaits[static_cast<std::size_t>(GaitState::idle)], 100);
  EXPECT_EQ(r.gaits[static_cast<std::size_t>(GaitState::walk)], 0);
}

// 1 s still, 3 s walking at 1 m/s, 2 s still: `idle` while still, `walk` on every walking
// frame, the stop's catch-up steps `step`, and `idle` once the feet are down.
TEST(StepStates, WalkReportsWalkAndTheStopEndsIdle) {
  FootStepper stepper;
  StepperInput in;
  StepperOutput out;
  in.leg_length_m = 0.85f;
  std::array<int, 3> still_start{}, walking{}, stop{};
  GaitState last = GaitState::idle;
  glm::vec3 balance{0.0f};
  for (int f = 0; f < 540; ++f) {
    const float t = static_cast<float>(f) / 90.0f;
    const bool walk = t >= 1.0f && t < 4.0f;
    in.t_ns = 1'000'000'000 + f * kFrameNs;
    in.velocity_mps = {0.0f, 0.0f, walk ? -1.0f : 0.0f};
    if (walk) balance.z -= 1.0f / 90.0f;
    in.balance_m = balance;
    for (std::size_t s = 0; s < 2; ++s) in.hip_m[s] = balance + glm::vec3(s == 0 ? -0.09f : 0.09f, 0.80f, 0.0f);
    ASSERT_TRUE(stepper.Run(in, out));
    const auto g = static_cast<std::size_t>(out.gait);
    if (t < 1.0f) ++still_start[g];
    else if (walk) ++walking[g];
    else ++stop[g];
    last = out.gait;
  }
  EXPECT_EQ(still_start[static_cast<std::size_t>(GaitState::idle)], 90);
  EXPECT_EQ(walking[static_cast<std::size_t>(GaitState::walk)], 270) << "every walking frame is `walk`";
  EXPECT_GT(stop[static_cast<std::size_t>(GaitState::step)], 0) << "the feet catch up with a step";
  EXPECT_EQ(stop[static_cast<std::size_t>(GaitState::walk)], 0);
  EXPECT_EQ(last, GaitState::idle);
}

// The solver: the whole body (head and hands) turns in place about the head's vertical by
// `turn_rad` over 1 s and holds for 14 s (a standing body's heading catches up with a look
// held long, to within the heading's 15 deg hysteresis). Returns the feet's lifts and the
// final heading; planted feet must not slide meanwhile.
int SolverTurnLifts(float turn_rad, const BodySolverConfig& cfg, float* heading_rad) {
  BodySolver solver(cfg);
  const BodyDimensions& b = solver.dimensions();
  BodyOutput out;
  Lifts lifts;
  std::array<glm::vec3, 2> planted_at{};
  float max_slide_m = 0.0f;
  for (int f = 0; f < 1350; ++f) {
    const float t = static_cast<float>(f) / 90.0f;
    const float yaw = turn_rad * std::clamp(t - 0.5f, 0.0f, 1.0f);
    const glm::quat q = HeadingRotation(yaw);
    const glm::vec3 head{0.0f, b.head_joint_height_m, 0.0f};
    const float hand_y = 0.48f * b.height_m;
    BodyInput in;
    in.t_ns = 1'000'000'000 + f * kFrameNs;
    in.head = {{head, q}, true, false};
    in.left_hand = {{glm::vec3(0.0f, hand_y, 0.0f) + q * glm::vec3(-0.2f, 0.0f, 0.0f), q}, true, false};
    in.right_hand = {{glm::vec3(0.0f, hand_y, 0.0f) + q * glm::vec3(0.2f, 0.0f, 0.0f), q}, true, false};
    EXPECT_TRUE(solver.Run(in, out));
    const auto& planted = solver.diagnostics().foot_planted;
    if (f == 0) planted_at = {out.joints_world[index(Bone::leftFoot)].position_m, out.joints_world[index(Bone::rightFoot)].position_m};
    for (std::size_t s = 0; s < 2; ++s) {
      const glm::vec3 a = out.joints_world[index(s == 0 ? Bone::leftFoot : Bone::rightFoot)].position_m;
      if (planted[s] && lifts.was[s]) {
        max_slide_m = proprio::test::WorseOf(max_slide_m, std::hypot(a.x - planted_at[s].x, a.z - planted_at[s].z));
      } else if (planted[s]) {
        planted_at[s] = a;
      }
    }
    lifts.Update(planted);
  }
  EXPECT_LT(max_slide_m, 1e-5f);
  *heading_rad = solver.diagnostics().heading_rad;
  EXPECT_NEAR(*heading_rad, turn_rad, 15.0f * kDeg) << "the heading followed the turn";
  return lifts.count;
}

TEST(StepStates, SolverTurnInPlaceStepsOnlyPastTheThreshold) {
  const float threshold = StepperParams{}.turn_threshold_rad;
  float heading = 0.0f;
  EXPECT_EQ(SolverTurnLifts(40.0f * kDeg, MarkerConfig(), &heading), 0) << "a 40 deg turn keeps the feet";
  EXPECT_LT(heading, threshold);
  EXPECT_GE(SolverTurnLifts(70.0f * kDeg, MarkerConfig(), &heading), 1) << "a 70 deg turn steps";
  EXPECT_GT(heading, threshold) << "the body (pelvis heading) turned past the threshold";
  BodySolverConfig no_turn_rule = MarkerConfig();
  no_turn_rule.stepper.turn_threshold_rad = 10.0f;
  EXPECT_EQ(SolverTurnLifts(70.0f * kDeg, no_turn_rule, &heading), 0) << "it is the turn rule that steps (the contrast)";
}

// The solver: the head sways sideways by `sway_m` over 2 s (0.1 m/s: no travel, no walk) and
// holds 3 s. The distance rule is switched off (its 14 cm would fire first), so only the
// balance point leaving the 16 cm support radius can step a foot.
int SolverSwayLifts(float sway_m, BodySolverConfig cfg, std::array<int, 3>* gaits = nullptr) {
  cfg.stepper.step_threshold_m = 10.0f;
  BodySolver solver(cfg);
  const BodyDimensions& b = solver.dimensions();
  BodyOutput out;
  Lifts lifts;
  for (int f = 0; f < 450; ++f) {
    const float t = static_cast<float>(f) / 90.0f;
    const glm::vec3 head{sway_m * std::clamp(t / 2.0f, 0.0f, 1.0f), b.head_joint_height_m, 0.0f};
    BodyInput in;
    in.t_ns = 1'000'000'000 + f * kFrameNs;
    in.head = {{head, glm::quat(1, 0, 0, 0)}, true, false};
    const float hand_y = 0.48f * b.height_m;
    in.left_hand = {{glm::vec3(head.x - 0.2f, hand_y, 0.0f), glm::quat(1, 0, 0, 0)}, true, false};
    in.right_hand = {{glm::vec3(head.x + 0.2f, hand_y, 0.0f), glm::quat(1, 0, 0, 0)}, true, false};
    EXPECT_TRUE(solver.Run(in, out));
    lifts.Update(solver.diagnostics().foot_planted);
    if (gaits != nullptr) ++(*gaits)[static_cast<std::size_t>(solver.diagnostics().gait)];
  }
  return lifts.count;
}

TEST(StepStates, SolverBalanceOutsideTheSupportRadiusSteps) {
  ASSERT_NEAR(StepperParams{}.support_radius_m, 0.16f, 1e-6f);
  EXPECT_EQ(SolverSwayLifts(0.10f, MarkerConfig()), 0) << "a 10 cm sway stays inside the support";
  std::array<int, 3> gaits{};
  EXPECT_GE(SolverSwayLifts(0.22f, MarkerConfig(), &gaits), 1) << "a 22 cm sway leaves it: a step";
  EXPECT_GT(gaits[static_cast<std::size_t>(GaitState::step)], 0);
  EXPECT_EQ(gaits[static_cast<std::size_t>(GaitState::walk)], 0) << "a sway is not a walk";
  BodySolverConfig no_support_rule = MarkerConfig();
  no_support_rule.stepper.support_radius_m = 10.0f;
  EXPECT_EQ(SolverSwayLifts(0.22f, no_support_rule), 0) << "it is the support rule that steps (the contrast)";
}

}  // namespace
}  // namespace proprio::ik
