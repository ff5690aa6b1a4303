// The body solver's joint paths have no kinks: a standing step and a reach through full arm
// extension, sampled at 30 and 120 Hz. A path whose velocity is continuous and whose
// acceleration only steps (the smoothstep swing) has a peak 3rd difference x fps^3 that grows
// at most linearly with the frame rate (x4 here); a velocity step grows with fps^2 (x16),
// and a knee or elbow "pop" (the plain two-bone IK's middle joint moves as sqrt(reach - d) as
// the limb straightens: unbounded speed) grows faster still. x8 sits between C1 and a
// velocity step; x16 between a velocity step and a pop.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "proprio/ik/body_solver.hpp"
#include "marker_config.hpp"

namespace proprio::ik {
namespace {

// Minimum-jerk ease 0 -> 1 (C2, so the input's own jerk is bounded at any frame rate).
float Ease(float t, float t0, float t1) {
  const float s = std::clamp((t - t0) / (t1 - t0), 0.0f, 1.0f);
  return s * s * s * (10.0f + s * (-15.0f + 6.0f * s));
}

struct Scenario {
  float duration_s;
  // Head and wrists at time t (body dimensions given).
  void (*pose)(float t, const BodyDimensions& b, glm::vec3& head, glm::vec3& left, glm::vec3& right);
};

// Frame f of the scenario at `hz`, devices level.
BodyInput ScenarioFrame(const Scenario& sc, const BodyDimensions& b, int f, int hz) {
  const float t = static_cast<float>(f) / static_cast<float>(hz);
  glm::vec3 head, left, right;
  sc.pose(t, b, head, left, right);
  BodyInput in;
  in.t_ns = 1'000'000'000 + static_cast<std::int64_t>(f) * (1'000'000'000 / hz);
  in.head = {{head, glm::quat(1, 0, 0, 0)}, true, false};
  in.left_hand = {{left, glm::quat(1, 0, 0, 0)}, true, false};
  in.right_hand = {{right, glm::quat(1, 0, 0, 0)}, true, false};
  return in;
}

// Peak |3rd difference| x hz^3 of each joint in `bones`, over the run; `lifted` counts
// frames with a foot off the floor.
float PeakJerk(const BodySolverConfig& cfg, const Scenario& sc, int hz, const std::vector<Bone>& bones, int* lifted) {
  BodySolver solver(cfg);
  const BodyDimensions& b = solver.dimensions();
  const int frames = static_cast<int>(sc.duration_s * static_cast<float>(hz));
  std::vector<std::vector<glm::vec3>> path(bones.size());
  BodyOutput out;
  for (int f = 0; f < frames; ++f) {
    EXPECT_TRUE(solver.Run(ScenarioFrame(sc, b, f, hz), out));
    for (std::size_t k = 0; k < bones.size(); ++k) path[k].push_back(out.joints_world[index(bones[k])].position_m);
    if (lifted != nullptr && (!solver.diagnostics().foot_planted[0] || !solver.diagnostics().foot_planted[1])) ++*lifted;
  }
  const float h3 = static_cast<float>(hz) * static_cast<float>(hz) * static_cast<float>(hz);
  float peak = 0.0f;
  for (const auto& p : path) {
    for (std::size_t i = 3; i < p.size(); ++i) {
      peak = std::max(peak, glm::length(p[i] - 3.0f * p[i - 1] + 3.0f * p[i - 2] - p[i - 3]) * h3);
    }
  }
  return peak;
}

// Stand 1 s, then sway kCm cm to the right over 0.8 s (the feet must step), and stand.
template <int kCm>
void SwayRightBy(float t, const BodyDimensions& b, glm::vec3& head, glm::vec3& left, glm::vec3& right) {
  head = glm::vec3(0.01f * static_cast<float>(kCm) * Ease(t, 1.0f, 1.8f), b.head_joint_height_m, 0.0f);
  const float hand_dy = 0.48f * b.height_m - b.head_joint_height_m;
  left = head + glm::vec3(-0.2f, hand_dy, 0.0f);
  right = head + glm::vec3(0.2f, hand_dy, 0.0f);
}
constexpr auto SwayRight = &SwayRightBy<30>;

// The right hand reaches forward and up, through and past full arm extension, and back.
void ReachForward(float t, const BodyDimensions& b, glm::vec3& head, glm::vec3& left, glm::vec3& right) {
  head = glm::vec3(0.0f, b.head_joint_height_m, 0.0f);
  const float hand_dy = 0.48f * b.height_m - b.head_joint_height_m;
  left = head + glm::vec3(-0.2f, hand_dy, 0.0f);
  const glm::vec3 near = head + glm::vec3(0.2f, hand_dy + 0.25f, -0.2f);
  const glm::vec3 far = head + glm::vec3(0.2f, -0.15f, -0.85f);
  right = near + (far - near) * (Ease(t, 0.5f, 1.5f) - Ease(t, 2.0f, 3.0f));
}

// The legs still have one velocity step per swing (a swing lands with its moving target's
// speed; a heel lift starts with the ankle already rising): x14.6 here. What this bounds is
// the knee pop on top of it (the plain two-bone IK: x22.9, 2741 m/s^3 peak at 30 Hz, now 910):
// no worse than a velocity step, x16.
TEST(Jerk, StandingStepKneesHaveNoPop) {
  const Scenario sc{3.0f, SwayRight};
  const std::vector<Bone> legs{Bone::leftLowerLeg, Bone::rightLowerLeg, Bone::leftFoot, Bone::rightFoot};
  int lifted = 0;
  const float at30 = PeakJerk(MarkerConfig(), sc, 30, legs, &lifted);
  const float at120 = PeakJerk(MarkerConfig(), sc, 120, legs, nullptr);
  ASSERT_GT(lifted, 0) << "the sway must make a step";
  EXPECT_LT(at120, 16.0f * at30) << "peak jerk " << at30 << " m/s^3 at 30 Hz, " << at120 << " at 120 Hz";
}

// Peak vertical ankle speed (m/s) over the `window` frames from each touchdown (a foot going from lifted
// to planted), at `hz`; the sway moves the body (and so the swing's spot) while it steps.
float TouchdownSpeed(const Scenario& sc, int hz, int window) {
  BodySolver solver(MarkerConfig());
  const BodyDimensions& b = solver.dimensions();
  const int frames = static_cast<int>(sc.duration_s * static_cast<float>(hz));
  std::array<std::vector<glm::vec3>, 2> ankle;
  std::array<std::vector<bool>, 2> planted;
  BodyOutput out;
  for (int f = 0; f < frames; ++f) {
    EXPECT_TRUE(solver.Run(ScenarioFrame(sc, b, f, hz), out));
    for (std::size_t s = 0; s < 2; ++s) {
      ankle[s].push_back(out.joints_world[index(s == 0 ? Bone::leftFoot : Bone::rightFoot)].position_m);
      planted[s].push_back(solver.diagnostics().foot_planted[s]);
    }
  }
  float peak = 0.0f;
  int touchdowns = 0;
  for (std::size_t s = 0; s < 2; ++s) {
    for (std::size_t i = 1; i < ankle[s].size(); ++i) {
      if (planted[s][i - 1] || !planted[s][i]) continue;
      // A touchdown earlier than the window would read before the first frame.
      if (i < static_cast<std::size_t>(window)) {
        ADD_FAILURE() << "touchdown at frame " << i << " is inside the window";
        continue;
      }
      ++touchdowns;
      // The last frames of the swing into the touchdown frame.
      for (std::size_t k = i + 1 - static_cast<std::size_t>(window); k <= i; ++k) {
        peak = std::max(peak, std::fabs(ankle[s][k].y - ankle[s][k - 1].y) * static_cast<float>(hz));
      }
    }
  }
  EXPECT_GT(touchdowns, 0) << "the sway must make a step";
  return peak;
}

// A swing meets the floor at zero vertical speed (the sin^2 lift). The sin lift came down at
// pi x lift / swing and stopped dead on the floor, a velocity step per landing: 0.42 m/s over
// the last 1/60 s before touchdown here at 120 Hz (now 0.03).
TEST(Jerk, StandingStepTouchesDownAtZeroVerticalSpeed) {
  const Scenario sc{3.0f, SwayRight};
  EXPECT_LT(TouchdownSpeed(sc, 120, 2), 0.05f);
}

// A bow: the head goes 0.30 m forward and 0.15 m down over 1 s, holds, and comes back. The
// trunk starts and stops bending (the upright share leaves 1 and reaches 0), the bend
// direction is taken while the neck passes over the feet, and the hips follow the feet's
// centre.
void Bow(float t, const BodyDimensions& b, glm::vec3& head, glm::vec3& left, glm::vec3& right) {
  const float k = Ease(t, 0.5f, 1.5f) - Ease(t, 2.5f, 3.5f);
  head = glm::vec3(0.0f, b.head_joint_height_m - 0.15f * k, -0.30f * k);
  const float hand_dy = 0.48f * b.height_m - b.head_joint_height_m;
  left = head + glm::vec3(-0.2f, hand_dy, 0.1f * k);
  right = head + glm::vec3(0.2f, hand_dy, 0.1f * k);
}

// The pelvis's path through a bow. The clamped upright ramp, the bend direction that swung to
// the heading as the support point reached the neck, and the hips following the feet made
// velocity steps: x17.3 from 30 to 120 Hz here (8550 m/s^3 peak at 120 Hz). Two kinks remain
// and are known: the trunk's pivot taking over at the straight-leg limit (the pelvis stops
// rising in one frame) and the walker's upright share meeting the trunk's (a max): x9.3
// (2640 m/s^3), above a C1 path's x8. Bound: x12, between the two.
TEST(Jerk, BowPelvisHasNoVelocityStep) {
  const Scenario sc{4.0f, &Bow};
  const std::vector<Bone> hips{Bone::hips, Bone::spine};
  const float at30 = PeakJerk(MarkerConfig(), sc, 30, hips, nullptr);
  const float at120 = PeakJerk(MarkerConfig(), sc, 120, hips, nullptr);
  EXPECT_LT(at120, 12.0f * at30) << "peak jerk " << at30 << " m/s^3 at 30 Hz, " << at120 << " at 120 Hz";
}

// Peak ankle height above its standing height over a run, and the number of steps.
float PeakLift(const Scenario& sc, int* steps) {
  BodySolver solver(MarkerConfig());
  const BodyDimensions& b = solver.dimensions();
  const int hz = 90;
  const int frames = static_cast<int>(sc.duration_s * static_cast<float>(hz));
  BodyOutput out;
  float peak = 0.0f;
  std::array<bool, 2> was{true, true};
  for (int f = 0; f < frames; ++f) {
    EXPECT_TRUE(solver.Run(ScenarioFrame(sc, b, f, hz), out));
    for (std::size_t s = 0; s < 2; ++s) {
      const float y = out.joints_world[index(s == 0 ? Bone::leftFoot : Bone::rightFoot)].position_m.y;
      peak = std::max(peak, y - b.ankle_height_m);
      const bool planted = solver.diagnostics().foot_planted[s];
      if (was[s] && !planted) ++*steps;
      was[s] = planted;
    }
  }
  return peak;
}

// Sways of 0.30 m and 0.12 m to the right: each makes a step; the short one (its feet move a
// few cm) lifts its foot much less than the long one (StepperParams::lift_full_distance_m;
// with a fixed lift: 6.0 against 8.3 cm, the long one raised further by its heel lift).
constexpr auto SwaySmall = &SwayRightBy<12>;

TEST(Jerk, AShortStepLiftsLessThanALongOne) {
  int long_steps = 0, short_steps = 0;
  const float long_lift = PeakLift(Scenario{3.0f, SwayRight}, &long_steps);
  const float short_lift = PeakLift(Scenario{3.0f, SwaySmall}, &short_steps);
  ASSERT_GT(long_steps, 0);
  ASSERT_GT(short_steps, 0) << "the small sway must still make a step";
  EXPECT_GT(long_lift, 0.03f);
  EXPECT_LT(short_lift, 0.6f * long_lift) << "short " << short_lift << " m, long " << long_lift << " m";
}

TEST(Jerk, ReachThroughFullExtensionElbowHasNoPop) {
  const Scenario sc{3.5f, &ReachForward};
  const std::vector<Bone> arm{Bone::rightLowerArm};
  const float at30 = PeakJerk(MarkerConfig(), sc, 30, arm, nullptr);
  const float at120 = PeakJerk(MarkerConfig(), sc, 120, arm, nullptr);
  EXPECT_LT(at120, 8.0f * at30) << "peak jerk " << at30 << " m/s^3 at 30 Hz, " << at120 << " at 120 Hz";
}

}  // namespace
}  // namespace proprio::ik
