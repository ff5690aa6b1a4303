// The improved classifier: cues, hold time and hysteresis bands.
#include <gtest/gtest.h>

#include <cmath>

#include "posture_test_util.hpp"
#include "proprio/ik/posture/classifier.hpp"
#include "proprio/ik/posture/improved.hpp"

using proprio::ik::Posture;
using proprio::ik::PostureClassifier;
using proprio::ik::PostureMode;
using proprio::ik::PostureOutput;
using namespace posture_test;
namespace pp = proprio::ik::posture;

namespace {

Posture Feed(PostureClassifier& c, std::int64_t& frame, glm::vec3 head, int frames,
             float pitch_rad = 0.0f) {
  PostureOutput out;
  for (int i = 0; i < frames; ++i) EXPECT_TRUE(c.Run(Input(frame++, head, pitch_rad), out));
  return out.state;
}

}  // namespace

TEST(ImprovedCues, ThresholdsInUnitsOfHeight) {
  const pp::ImprovedParams p;
  float m = 0.0f;
  pp::ImprovedCues c;
  EXPECT_EQ(pp::ClassifyCues(p, c, Posture::stand, m), Posture::stand);
  c.height_frac = 0.6f;
  EXPECT_EQ(pp::ClassifyCues(p, c, Posture::stand, m), Posture::crouch);
  c.height_frac = 0.87f;  // dropped but not deep: a lean while the hands stay up
  EXPECT_EQ(pp::ClassifyCues(p, c, Posture::stand, m), Posture::lean);
  c.lowest_hand_frac = 0.3f;  // ... and a crouch when a hand is near the floor
  EXPECT_EQ(pp::ClassifyCues(p, c, Posture::stand, m), Posture::crouch);
  c = {};
  c.height_frac = 0.935f;  // slightly low, looking ahead: stand; looking down: lean
  EXPECT_EQ(pp::ClassifyCues(p, c, Posture::stand, m), Posture::stand);
  c.pitch_rad = -0.8f;
  EXPECT_EQ(pp::ClassifyCues(p, c, Posture::stand, m), Posture::lean);
  c = {};
  c.height_frac = 1.1f;  // above standing height: feet off the floor
  EXPECT_EQ(pp::ClassifyCues(p, c, Posture::stand, m), Posture::step);
}

TEST(ImprovedCues, WalkingSpeedIsAStepButASquatsForwardMotionIsNot) {
  const pp::ImprovedParams p;
  float m = 0.0f;
  pp::ImprovedCues walk;
  walk.speed_mps = 1.1f;
  walk.vertical_speed_mps = 0.1f;
  EXPECT_EQ(pp::ClassifyCues(p, walk, Posture::stand, m), Posture::step);
  pp::ImprovedCues squat = walk;
  squat.speed_mps = 0.8f;
  squat.vertical_speed_mps = -1.6f;
  squat.height_frac = 0.9f;
  EXPECT_NE(pp::ClassifyCues(p, squat, Posture::stand, m), Posture::step);
}

TEST(ImprovedCues, HysteresisBandKeepsTheCurrentState) {
  const pp::ImprovedParams p;
  float m = 0.0f;
  pp::ImprovedCues c;
  c.height_frac = p.crouch_height_frac + 0.5f * p.band_frac;  // just above the threshold
  EXPECT_EQ(pp::ClassifyCues(p, c, Posture::crouch, m), Posture::crouch);
  EXPECT_NE(pp::ClassifyCues(p, c, Posture::stand, m), Posture::crouch);
  c.height_frac = p.crouch_height_frac + 2.0f * p.band_frac;  // clearly above: leaves crouch
  EXPECT_NE(pp::ClassifyCues(p, c, Posture::crouch, m), Posture::crouch);
  // Step speed: entered above the enter speed, kept down to the exit speed.
  pp::ImprovedCues s;
  s.speed_mps = 0.5f * (p.step_enter_speed_mps + p.step_exit_speed_mps);
  EXPECT_EQ(pp::ClassifyCues(p, s, Posture::step, m), Posture::step);
  EXPECT_EQ(pp::ClassifyCues(p, s, Posture::stand, m), Posture::stand);
}

TEST(Improved, NewStateNeedsTheHoldTime) {
  PostureClassifier c(PostureMode::improved);
  std::int64_t f = 0;
  EXPECT_EQ(Feed(c, f, {0, kH, 0}, 30), Posture::stand);
  // One frame of a deep drop (a glitch) is not reported.
  EXPECT_EQ(Feed(c, f, {0, 0.5f * kH, 0}, 1), Posture::stand);
  EXPECT_EQ(Feed(c, f, {0, kH, 0}, 10), Posture::stand);
  // A sustained drop is reported once it has lasted hold_s (3 frames at 60 Hz).
  const pp::ImprovedParams p;
  const int hold_frames = static_cast<int>(std::ceil(p.hold_s * 60.0f)) + 1;
  EXPECT_EQ(Feed(c, f, {0, 0.5f * kH, 0}, 1), Posture::stand);
  EXPECT_EQ(Feed(c, f, {0, 0.5f * kH, 0}, hold_frames), Posture::crouch);
}

TEST(Improved, NoChatterAtTheCrouchThreshold) {
  const pp::ImprovedParams p;
  PostureClassifier c(PostureMode::improved);
  std::int64_t f = 0;
  EXPECT_EQ(Feed(c, f, {0, 0.6f * kH, 0}, 30), Posture::crouch);
  // Rise slowly (4 s) to just under the threshold, then oscillate +-0.8 band around it
  // every frame: it stays crouch every frame.
  PostureOutput out;
  const float top = p.crouch_height_frac - 0.8f * p.band_frac;
  for (int i = 1; i <= 240; ++i) {
    const float v = 0.6f + (top - 0.6f) * static_cast<float>(i) / 240.0f;
    ASSERT_TRUE(c.Run(Input(f++, {0, v * kH, 0}), out));
    ASSERT_EQ(out.state, Posture::crouch) << i;
  }
  for (int i = 0; i < 120; ++i) {
    const float v = p.crouch_height_frac + (i % 2 ? 0.8f : -0.8f) * p.band_frac;
    ASSERT_TRUE(c.Run(Input(f++, {0, v * kH, 0}), out));
    EXPECT_EQ(out.state, Posture::crouch) << i;
  }
}

TEST(Improved, WalkingIsAStepAndStoppingEndsIt) {
  PostureClassifier c(PostureMode::improved);
  std::int64_t f = 0;
  glm::vec3 head{0, kH, 0};
  PostureOutput out;
  int first_step = -1;
  for (int i = 0; i < 60; ++i) {  // 1.2 m/s forward for 1 s
    head.x += 1.2f / 60.0f;
    ASSERT_TRUE(c.Run(Input(f++, head), out));
    if (out.state == Posture::step && first_step < 0) first_step = i;
  }
  EXPECT_EQ(out.state, Posture::step);
  EXPECT_GE(first_step, 1);
  EXPECT_LE(first_step, 15);  // within a quarter second
  // Standing still where the walk ended: stand again within half a second (the speed
  // filter decays, then the step exit hold), wherever the body-frame origin is.
  EXPECT_EQ(Feed(c, f, head, 30), Posture::stand);
}

TEST(Improved, ConfidenceIsLowNearAThresholdAndHighFarFromIt) {
  const pp::ImprovedParams p;
  PostureClassifier deep(PostureMode::improved), edge(PostureMode::improved);
  std::int64_t f1 = 0, f2 = 0;
  PostureOutput a, b;
  const float edge_top = p.crouch_height_frac + 0.5f * p.band_frac;
  for (int i = 0; i < 660; ++i) {
    // `edge` crouches deep, then rises slowly (10 s, so that the look-ahead along the rise
    // stays inside the band) to just inside the band that keeps it crouched, and stays 1 s.
    const float edge_v = i < 600 ? 0.5f + (edge_top - 0.5f) * static_cast<float>(i) / 600.0f
                                 : edge_top;
    ASSERT_TRUE(deep.Run(Input(f1++, {0, 0.5f * kH, 0}), a));
    ASSERT_TRUE(edge.Run(Input(f2++, {0, edge_v * kH, 0}), b));
  }
  EXPECT_EQ(a.state, Posture::crouch);
  EXPECT_EQ(b.state, Posture::crouch);
  EXPECT_GT(a.confidence, b.confidence);
  EXPECT_LE(a.confidence, 1.0f);
  EXPECT_GE(b.confidence, 0.0f);
}

TEST(Improved, TimeGoingBackwardsRestartsTheSpeedFilter) {
  PostureClassifier c(PostureMode::improved);
  PostureOutput out;
  ASSERT_TRUE(c.Run(Input(100, {0, kH, 0}), out));
  // A 0.2 m jump backwards in time must not read as a 12 m/s walk.
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(c.Run(Input(50 + i, {0.2f, kH, 0}), out));
  EXPECT_EQ(out.state, Posture::stand);
}
