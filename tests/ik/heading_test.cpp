// Pelvis heading: the body turns only when the estimate is more than 15 deg off, then
// follows it; hands behind the pelvis carry no weight. A standing user's hips follow only
// part of a look to the side; a walking one faces the gaze.
#include <cmath>

#include <gtest/gtest.h>

#include "proprio/ik/pelvis_heading.hpp"

namespace proprio::ik {
namespace {

constexpr float kDeg = 3.14159265f / 180.0f;

HeadingInput Gaze(float yaw_rad, std::int64_t t_ns) {
  HeadingInput in;
  in.t_ns = t_ns;
  in.gaze = {-std::sin(yaw_rad), 0.0f, -std::cos(yaw_rad)};
  in.head_m = {0.0f, 1.6f, 0.0f};
  in.pelvis_m = {0.0f, 1.0f, 0.0f};
  return in;
}

float RunFor(PelvisHeadingFilter& f, float yaw_rad, float seconds, std::int64_t& t_ns,
             float travel_mps = 0.0f) {
  HeadingOutput out;
  for (int i = 0; i < static_cast<int>(seconds * 90.0f); ++i) {
    t_ns += 11'111'111;
    HeadingInput in = Gaze(yaw_rad, t_ns);
    in.travel_speed_mps = travel_mps;
    EXPECT_TRUE(f.Run(in, out));
  }
  return out.heading_rad;
}

// The paper's estimate: the plain gaze (no standing share) plus the hands.
HeadingParams Paper() {
  HeadingParams p;
  p.gaze_share = 1.0f;
  p.hand_weight = 0.5f;
  return p;
}

TEST(PelvisHeading, HysteresisAtFifteenDegrees) {
  PelvisHeadingFilter f(Paper());
  std::int64_t t = 1;
  EXPECT_NEAR(RunFor(f, 0.0f, 0.5f, t), 0.0f, 1e-5f);
  EXPECT_NEAR(RunFor(f, 14.0f * kDeg, 2.0f, t), 0.0f, 1e-5f) << "14 deg: no turn";
  EXPECT_NEAR(RunFor(f, 16.0f * kDeg, 2.0f, t), 16.0f * kDeg, 2.5f * kDeg) << "16 deg: turns";
  const float settled = RunFor(f, 16.0f * kDeg, 0.1f, t);
  // Back to 4 deg (12 deg off the new heading): stays.
  EXPECT_NEAR(RunFor(f, 4.0f * kDeg, 2.0f, t), settled, 1e-5f);
  // The other way past 15 deg: follows.
  EXPECT_NEAR(RunFor(f, -30.0f * kDeg, 2.0f, t), -30.0f * kDeg, 2.5f * kDeg);
}

TEST(PelvisHeading, TurnIsInterpolatedNotSnapped) {
  PelvisHeadingFilter f(Paper());
  std::int64_t t = 1;
  RunFor(f, 0.0f, 0.2f, t);
  HeadingOutput out;
  t += 11'111'111;
  ASSERT_TRUE(f.Run(Gaze(90.0f * kDeg, t), out));
  EXPECT_TRUE(out.turning);
  EXPECT_LT(out.heading_rad, 10.0f * kDeg);  // one frame moves only a little
  EXPECT_GT(out.heading_rad, 0.0f);
}

TEST(PelvisHeading, HandWeightFallsToZeroBehindThePelvis) {
  PelvisHeadingFilter f(Paper());
  HeadingInput in = Gaze(0.0f, 1);
  in.right_valid = true;
  in.right_hand_m = {0.5f, 1.0f, 0.3f};  // to the right and behind the pelvis
  EXPECT_NEAR(f.Estimate(in, 0.0f), 0.0f, 1e-5f);
  in.right_hand_m = {0.5f, 1.0f, -0.6f};  // to the right, well in front: pulls right
  const float pulled = f.Estimate(in, 0.0f);
  EXPECT_LT(pulled, -5.0f * kDeg);  // yaw < 0 is a turn to the right
  in.right_hand_m = {0.5f, 1.0f, -0.1f};  // barely in front: weaker pull
  const float weak = f.Estimate(in, 0.0f);
  EXPECT_LT(weak, 0.0f);
  EXPECT_GT(weak, pulled);
}

TEST(PelvisHeading, StandingHipsFollowOnlyPartOfALookToTheSide) {
  const HeadingParams p;  // defaults: share 0.45, anchor 8 s
  PelvisHeadingFilter f(p);
  std::int64_t t = 1;
  RunFor(f, 0.0f, 0.5f, t);
  // A 90 deg look to the side while standing: the hips turn by about the share of it.
  const float after_1s = RunFor(f, 90.0f * kDeg, 1.0f, t);
  EXPECT_GT(after_1s, 0.8f * p.gaze_share * 90.0f * kDeg);
  EXPECT_LT(after_1s, 1.3f * p.gaze_share * 90.0f * kDeg) << "the hips do not follow the whole look";
  // A look held for long: the body comes round to it (the anchor follows).
  EXPECT_NEAR(RunFor(f, 90.0f * kDeg, 40.0f, t), 90.0f * kDeg, 16.0f * kDeg);
  // A look that is under the threshold after the share (20 deg x 0.45) turns nothing.
  PelvisHeadingFilter g(p);
  std::int64_t t2 = 1;
  RunFor(g, 0.0f, 0.5f, t2);
  EXPECT_NEAR(RunFor(g, 20.0f * kDeg, 1.0f, t2), 0.0f, 1e-5f);
}

TEST(PelvisHeading, WalkingFacesTheWholeGaze) {
  PelvisHeadingFilter f;
  std::int64_t t = 1;
  RunFor(f, 0.0f, 0.5f, t, 1.2f);
  EXPECT_NEAR(RunFor(f, 90.0f * kDeg, 1.0f, t, 1.2f), 90.0f * kDeg, 2.5f * kDeg);
}

}  // namespace
}  // namespace proprio::ik
