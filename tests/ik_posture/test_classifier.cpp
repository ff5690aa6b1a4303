// PostureClassifier: validation and the two paper modes through the public API.
#include <gtest/gtest.h>

#include <cmath>

#include "posture_test_util.hpp"
#include "proprio/ik/posture/classifier.hpp"

using proprio::ik::Posture;
using proprio::ik::PostureClassifier;
using proprio::ik::PostureMode;
using proprio::ik::PostureOutput;
using namespace posture_test;

TEST(PostureClassifier, RejectsBadInputAndLeavesTheOutputAlone) {
  PostureClassifier c;
  EXPECT_EQ(c.mode(), PostureMode::improved);  // the default
  PostureOutput out{Posture::lean, 0.25f};
  auto bad = Input(0, {NAN, kH, 0});
  EXPECT_FALSE(c.Validate(bad));
  EXPECT_FALSE(c.Run(bad, out));
  EXPECT_EQ(out.state, Posture::lean);
  EXPECT_EQ(out.confidence, 0.25f);
  auto zero_q = Input(0, {0, kH, 0});
  zero_q.head_orientation_body = glm::quat(0, 0, 0, 0);
  EXPECT_FALSE(c.Validate(zero_q));
  auto tiny = Input(0, {0, kH, 0});
  tiny.standing_head_height_m = 0.1f;
  EXPECT_FALSE(c.Validate(tiny));
  auto hands = Input(0, {0, kH, 0});
  hands.hands_valid = true;
  hands.left_hand_body_m = {INFINITY, 0, 0};
  EXPECT_FALSE(c.Validate(hands));
  hands.hands_valid = false;  // invalid hands are not looked at
  EXPECT_TRUE(c.Validate(hands));
}

TEST(PostureClassifier, PaperExactIgnoresSidewaysAsPrintedSensibleDoesNot) {
  PostureClassifier exact(PostureMode::paper_exact), sensible(PostureMode::paper_sensible);
  PostureOutput a, b;
  // Head 0.5 m to the side at standing height.
  ASSERT_TRUE(exact.Run(Input(0, {0, kH, 0.5f}), a));
  ASSERT_TRUE(sensible.Run(Input(0, {0, kH, 0.5f}), b));
  EXPECT_EQ(a.state, Posture::stand);
  EXPECT_EQ(b.state, Posture::step);
  // Straight down: both call it crouch, with a confidence in [0.5, 1].
  ASSERT_TRUE(exact.Run(Input(1, {0, 0.7f * kH, 0}), a));
  ASSERT_TRUE(sensible.Run(Input(1, {0, 0.7f * kH, 0}), b));
  EXPECT_EQ(a.state, Posture::crouch);
  EXPECT_EQ(b.state, Posture::crouch);
  EXPECT_GE(a.confidence, 0.5f);
  EXPECT_LE(a.confidence, 1.0f);
  EXPECT_GE(b.confidence, 0.5f);
  EXPECT_LE(b.confidence, 1.0f);
}

TEST(PostureClassifier, ResetForgetsTheHistory) {
  PostureClassifier c;
  PostureOutput out;
  for (int i = 0; i < 30; ++i) ASSERT_TRUE(c.Run(Input(i, {0, 0.5f * kH, 0}), out));
  EXPECT_EQ(out.state, Posture::crouch);
  c.Reset();
  ASSERT_TRUE(c.Run(Input(31, {0, kH, 0}), out));
  EXPECT_EQ(out.state, Posture::stand);  // no pending hold from before the reset
}
