// The improved classifier on synthetic head (and hand) trajectories at 60 Hz, fed the way
// the solver feeds it: the body-frame origin follows the feet (it jumps to under the head
// at every footfall), and the world head and heading come alongside.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "posture_test_util.hpp"
#include "proprio/ik/posture/classifier.hpp"

using proprio::ik::Posture;
using proprio::ik::PostureClassifier;
using proprio::ik::PostureInput;
using proprio::ik::PostureMode;
using proprio::ik::PostureOutput;
using namespace posture_test;

namespace {

constexpr float kPi = std::numbers::pi_v<float>;
constexpr float kDt_s = 1.0f / 60.0f;

// One frame with the heading along world -Z (body x = world -Z, body z = world +X), the body
// origin at `origin_world` on the floor, both hands at `hand_y_m`.
PostureInput Frame(std::int64_t frame, glm::vec3 head_world, glm::vec3 origin_world,
                   float pitch_rad, float hand_y_m) {
  const glm::vec3 d = head_world - origin_world;
  PostureInput in = Input(frame, {-d.z, head_world.y, d.x}, pitch_rad);
  in.left_hand_body_m = {0.1f, hand_y_m, -0.2f};
  in.right_hand_body_m = {0.1f, hand_y_m, 0.2f};
  in.hands_valid = true;
  in.head_world_m = head_world;
  in.heading_rad = 0.0f;
  in.head_world_valid = true;
  return in;
}

// Counts of reported states over a run.
struct Tally {
  int n[4] = {0, 0, 0, 0};
  void Add(Posture p) { ++n[static_cast<int>(p)]; }
  [[nodiscard]] int of(Posture p) const { return n[static_cast<int>(p)]; }
};

float Ease(float u) { return 0.5f - 0.5f * std::cos(kPi * std::clamp(u, 0.0f, 1.0f)); }

}  // namespace

TEST(Trajectories, WalkingHeadIsAStepEvenThoughTheBodyOriginFollowsTheFeet) {
  // A slow, a normal and a fast walk; the gait bob and sway grow with the speed.
  for (const float speed_mps : {0.7f, 1.1f, 1.5f}) {
    PostureClassifier c;
    PostureOutput out;
    glm::vec3 origin{0.0f};
    Tally after_start;
    int first_step = -1;
    const float steps_hz = 1.4f + 0.6f * speed_mps;
    const float bob_m = 0.012f + 0.008f * speed_mps;
    for (int i = 0; i < 300; ++i) {  // 5 s
      const float t = static_cast<float>(i) * kDt_s;
      const glm::vec3 head{0.03f * std::sin(kPi * steps_hz * t),  // sway: one cycle per 2 steps
                           kH - bob_m + bob_m * std::cos(2.0f * kPi * steps_hz * t),  // bob
                           -speed_mps * t};
      // A footfall re-centres the feet under the head (what the solver's stepper does).
      if (i % static_cast<int>(60.0f / steps_hz) == 0) origin = {head.x, 0.0f, head.z};
      ASSERT_TRUE(c.Run(Frame(i, head, origin, -0.1f, 0.9f), out));
      if (out.state == Posture::step && first_step < 0) first_step = i;
      if (i >= 15) after_start.Add(out.state);
    }
    EXPECT_GE(first_step, 0) << speed_mps;
    EXPECT_LE(first_step, 12) << speed_mps;  // within 0.2 s
    EXPECT_EQ(after_start.of(Posture::step), 285)
        << speed_mps << " m/s: every frame after the first quarter second";
  }
}

TEST(Trajectories, SlowCrouchIsACrouchAndNeverAStep) {
  PostureClassifier c;
  PostureOutput out;
  Tally t;
  for (int i = 0; i < 300; ++i) {  // 1 s standing, 2 s down to 0.55 h, 2 s at the bottom
    const float u = Ease((static_cast<float>(i) * kDt_s - 1.0f) / 2.0f);
    const glm::vec3 head{0.0f, kH * (1.0f - 0.45f * u), -0.12f * kH * u};  // and a bit forward
    const float hand_y = kH * (0.6f - 0.3f * u);                            // hands to the floor
    ASSERT_TRUE(c.Run(Frame(i, head, {0, 0, 0}, -0.5f * u, hand_y), out));
    t.Add(out.state);
    if (i < 50) {
      EXPECT_EQ(out.state, Posture::stand) << i;
    }
  }
  EXPECT_EQ(out.state, Posture::crouch);
  EXPECT_EQ(t.of(Posture::step), 0);
  EXPECT_GE(t.of(Posture::crouch), 150);  // the last 2 s and most of the way down
}

TEST(Trajectories, BowIsALeanAndNeverAStep) {
  PostureClassifier c;
  PostureOutput out;
  Tally t;
  // The trunk (pelvis at 0.52 h, head 0.48 h above it) tips forward 45 deg over 2 s, holds for
  // 1 s and comes back up over 2 s; the head pitches down with it, the hands hang at 0.6 h.
  for (int i = 0; i < 360; ++i) {
    const float s = static_cast<float>(i) * kDt_s;
    const float tilt = 0.785f * (s < 3.0f ? Ease((s - 0.5f) / 2.0f) : 1.0f - Ease((s - 3.5f) / 2.0f));
    const glm::vec3 head{0.0f, kH * (0.52f + 0.48f * std::cos(tilt)),
                         -kH * 0.48f * std::sin(tilt)};
    ASSERT_TRUE(c.Run(Frame(i, head, {0, 0, 0}, -tilt - 0.2f, 0.6f * kH), out));
    t.Add(out.state);
    if (i == 180) {
      EXPECT_EQ(out.state, Posture::lean) << "at the deepest point";
    }
  }
  EXPECT_EQ(out.state, Posture::stand);  // upright again
  EXPECT_EQ(t.of(Posture::step), 0);
  EXPECT_EQ(t.of(Posture::crouch), 0);
  EXPECT_GE(t.of(Posture::lean), 90);
}

TEST(Trajectories, StandingSwayNodAndLookingDownStayStand) {
  PostureClassifier c;
  PostureOutput out;
  Tally t;
  for (int i = 0; i < 600; ++i) {  // 10 s
    const float s = static_cast<float>(i) * kDt_s;
    const glm::vec3 head{0.04f * std::sin(2.0f * kPi * 0.5f * s),  // weight shifts side to side
                         kH - 0.01f - 0.01f * std::sin(2.0f * kPi * 0.3f * s),
                         0.03f * std::sin(2.0f * kPi * 0.7f * s)};  // and fore and aft
    // Nodding +-20 deg, then looking down at the hands (60 deg) for the last 4 s.
    const float pitch = s < 6.0f ? 0.35f * std::sin(2.0f * kPi * 1.0f * s) : -1.05f;
    ASSERT_TRUE(c.Run(Frame(i, head, {0, 0, 0}, pitch, 0.9f * kH), out));
    t.Add(out.state);
  }
  EXPECT_EQ(t.of(Posture::stand), 600);
}

TEST(Trajectories, ASessionThatStartsMidWalkIsAStepWithinAFewFrames) {
  PostureClassifier c;
  PostureOutput out;
  int first_step = -1;
  for (int i = 0; i < 30; ++i) {
    const glm::vec3 head{0.0f, kH, -1.3f * static_cast<float>(i) * kDt_s};
    ASSERT_TRUE(c.Run(Frame(i, head, {0, 0, 0}, 0.0f, 0.9f * kH), out));
    if (out.state == Posture::step && first_step < 0) first_step = i;
  }
  // The restarted velocity filter averages its first samples instead of rising from zero.
  EXPECT_GE(first_step, 1);
  EXPECT_LE(first_step, 4);
}

TEST(Trajectories, ADropOutRestartsTheVelocityFilter) {
  PostureClassifier c;
  PostureOutput out;
  ASSERT_TRUE(c.Run(Frame(0, {0, kH, 0}, {0, 0, 0}, 0.0f, 0.9f * kH), out));
  // Tracking comes back 1 s later, 0.8 m away: not a 0.8 m/s walk, since no velocity is
  // taken across a gap.
  for (int i = 60; i < 90; ++i) {
    ASSERT_TRUE(c.Run(Frame(i, {0.8f, kH, 0}, {0, 0, 0}, 0.0f, 0.9f * kH), out));
    EXPECT_EQ(out.state, Posture::stand) << i;
  }
}
