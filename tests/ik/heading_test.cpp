// Pelvis heading: the body turns only when the estimate is more than 15 deg off, then
// follows it; hands behind the pelvis carry no weight.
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

float RunFor(PelvisHeadingFilter& f, float yaw_rad, float seconds, std::int64_t& t_ns) {
  HeadingOutput out;
  for (int i = 0; i < static_cast<int>(seconds * 90.0f); ++i) {
    t_ns += 11'111'111;
    EXPECT_TRUE(f.Run(Gaze(yaw_rad, t_ns), out));
  }
  return out.heading_rad;
}

TEST(PelvisHeading, HysteresisAtFifteenDegrees) {
  PelvisHeadingFilter f;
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
  PelvisHeadingFilter f;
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
  PelvisHeadingFilter f;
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

}  // namespace
}  // namespace proprio::ik
