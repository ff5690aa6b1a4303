// Synthetic truths for ImuFilter: exact sensor data from known trajectories.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "proprio/fusion/imu_filter.hpp"
#include "proprio/fusion/madgwick.hpp"
#include "synthetic.hpp"
#include "proprio_test/worst.hpp"

namespace proprio::fusion {
namespace {

using test::angle_deg;
using test::heading_deg;
using test::inclination_deg;
using test::make_sample;

constexpr std::int64_t kDt285Hz_ns = 3'500'000;
const glm::quat kTilted = glm::normalize(glm::angleAxis(0.4f, glm::vec3(1, 0, 0)) *
                                         glm::angleAxis(-0.3f, glm::vec3(0, 1, 0)) *
                                         glm::angleAxis(0.9f, glm::vec3(0, 0, 1)));

// Constant body rate about each sensor axis in turn: 9D error stays small throughout.
TEST(ImuFilterSynthetic, ConstantRatesPerAxisAreTracked) {
  for (int axis = 0; axis < 3; ++axis) {
    glm::vec3 w(0.0f);
    w[axis] = 1.5f;  // rad/s, 86 deg/s
    ImuFilter f;
    float worst_9d = 0.0f;
    float worst_incl_6d = 0.0f;
    for (int i = 0; i <= 20 * 285; ++i) {
      const float t = static_cast<float>(i) * 0.0035f;
      const glm::quat truth = glm::normalize(kTilted * glm::angleAxis(1.5f * t, glm::normalize(w)));
      f.update(make_sample(i * kDt285Hz_ns, truth, w));
      worst_9d = proprio::test::WorseOf(worst_9d, angle_deg(f.quat_9d(), truth));
      worst_incl_6d = proprio::test::WorseOf(worst_incl_6d, inclination_deg(f.quat_6d(), truth));
    }
    EXPECT_LT(worst_9d, 0.5f) << "axis " << axis;
    EXPECT_LT(worst_incl_6d, 0.5f) << "axis " << axis;
    EXPECT_FALSE(f.flags().at_rest) << "a steady spin is not rest, axis " << axis;
  }
}

// Stated time: a constant bias is learned at rest to 0.05 deg/s within 3 s of the start
// (1.5 s to detect rest, then the Kalman update), and flagged as converged.
TEST(ImuFilterSynthetic, GyroBiasLearnedAtRestWithin3s) {
  const glm::vec3 bias(0.010f, -0.008f, 0.012f);  // rad/s (0.57, -0.46, 0.69 deg/s)
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(0.0f, 0.002f);
  ImuFilter f;
  bool rest_too_early = false;
  for (int i = 0; i <= 3 * 285; ++i) {
    drivers::ImuSample s = make_sample(i * kDt285Hz_ns, kTilted, glm::vec3(0.0f));
    s.gyr_radps = bias + glm::vec3(noise(rng), noise(rng), noise(rng));
    f.update(s);
    if (i < 285 && f.flags().at_rest) rest_too_early = true;
  }
  EXPECT_FALSE(rest_too_early);
  EXPECT_TRUE(f.flags().at_rest);
  EXPECT_TRUE(f.flags().bias_converged);
  const glm::vec3 err_degps = (f.bias_radps() - bias) * 57.2957795f;
  EXPECT_LT(std::fabs(err_degps.x), 0.05f);
  EXPECT_LT(std::fabs(err_degps.y), 0.05f);
  EXPECT_LT(std::fabs(err_degps.z), 0.05f);
}

// A step in the field (dip 69 -> 51 deg, its heading 52 deg away) must not pull the 9D
// heading: flagged within 0.1 s and heading error below 1 deg for the next 20 s.
TEST(ImuFilterSynthetic, MagneticStepIsRejected) {
  const glm::vec3 w(0.0f, 0.0f, 0.3f);  // slow turn so heading is exercised
  const glm::vec3 disturbed = test::kFieldEnu_uT + glm::vec3(20.0f, 0.0f, 10.0f);
  ImuFilter f;
  float worst_after = 0.0f;
  bool flagged = false;
  for (int i = 0; i <= 50 * 285; ++i) {
    const float t = static_cast<float>(i) * 0.0035f;
    const glm::quat truth = glm::normalize(kTilted * glm::angleAxis(0.3f * t, glm::vec3(0, 0, 1)));
    const bool step = t >= 30.0f;
    f.update(make_sample(i * kDt285Hz_ns, truth, w, glm::vec3(0.0f),
                         step ? disturbed : test::kFieldEnu_uT));
    if (step && t < 30.1f && f.flags().mag_disturbed) flagged = true;
    if (step) worst_after = proprio::test::WorseOf(worst_after, heading_deg(f.quat_9d(), truth));
  }
  EXPECT_TRUE(flagged);
  EXPECT_LT(worst_after, 1.0f);
}

// Zero-mean horizontal bursts of 4 m/s^2 (a hand moving and stopping) every 3 s: a
// filter that trusts the instantaneous accelerometer tilts (our Madgwick baseline, beta 0.12,
// by several degrees); the low-pass in I keeps the tilt below 2 deg.
TEST(ImuFilterSynthetic, LinearAccelerationBurstsDoNotTilt) {
  ImuFilter f;
  f.set_use_mag(false);
  Madgwick baseline;
  float worst = 0.0f;
  float worst_baseline = 0.0f;
  for (int i = 0; i <= 40 * 285; ++i) {
    const float t = static_cast<float>(i) * 0.0035f;
    const float phase = std::fmod(t, 3.0f);
    glm::vec3 lin(0.0f);
    if (t > 5.0f && phase < 0.5f) lin = glm::vec3(4.0f, 1.0f, 0.0f);
    if (t > 5.0f && phase >= 0.5f && phase < 1.0f) lin = glm::vec3(-4.0f, -1.0f, 0.0f);
    const auto s = make_sample(i * kDt285Hz_ns, kTilted, glm::vec3(0.0f), lin);
    f.update(s);
    baseline.update(s, false);
    if (t > 5.0f) {
      worst = proprio::test::WorseOf(worst, inclination_deg(f.quat_6d(), kTilted));
      worst_baseline = proprio::test::WorseOf(worst_baseline, inclination_deg(baseline.quat(), kTilted));
    }
  }
  std::printf("burst tilt: ours %.2f deg, Madgwick %.2f deg\n", static_cast<double>(worst),
              static_cast<double>(worst_baseline));
  EXPECT_LT(worst, 2.0f);
  EXPECT_LT(worst, 0.5f * worst_baseline);
}

// Jittered intervals (2-6 ms) and 100 ms dropouts every second: timestamps drive the
// integration, so the error stays small.
TEST(ImuFilterSynthetic, IrregularIntervalsAndDroppedSamples) {
  const glm::vec3 axis = glm::normalize(glm::vec3(0.2f, 0.5f, 1.0f));
  const float rate = 0.7f;
  std::mt19937 rng(3);
  std::uniform_int_distribution<std::int64_t> jitter(2'000'000, 6'000'000);
  ImuFilter f;
  std::int64_t t_ns = 0;
  float worst = 0.0f;
  std::int64_t next_drop_ns = 1'000'000'000;
  while (t_ns < 20'000'000'000) {
    t_ns += jitter(rng);
    if (t_ns > next_drop_ns) {  // drop 100 ms worth of samples
      t_ns += 100'000'000;
      next_drop_ns += 1'000'000'000;
    }
    const float t = static_cast<float>(t_ns) * 1e-9f;
    const glm::quat truth = glm::normalize(kTilted * glm::angleAxis(rate * t, axis));
    f.update(make_sample(t_ns, truth, rate * axis));
    if (t > 1.0f) worst = proprio::test::WorseOf(worst, angle_deg(f.quat_9d(), truth));
  }
  EXPECT_LT(worst, 1.0f);
}

TEST(ImuFilterSynthetic, DuplicateAndBackwardTimestampsAreIgnored) {
  ImuFilter f;
  EXPECT_TRUE(f.update(make_sample(1000, kTilted, glm::vec3(0.0f))));
  EXPECT_TRUE(f.update(make_sample(4'000'000, kTilted, glm::vec3(0.0f))));
  const glm::quat before = f.quat_9d();
  EXPECT_FALSE(f.update(make_sample(4'000'000, kTilted, glm::vec3(5.0f))));
  EXPECT_FALSE(f.update(make_sample(2'000'000, kTilted, glm::vec3(5.0f))));
  EXPECT_LT(angle_deg(f.quat_9d(), before), 1e-4f);
}

// A non-finite gyro drops the sample; a non-finite field drops only the magnetometer part.
TEST(ImuFilterSynthetic, NonFiniteSamplesAreDropped) {
  ImuFilter f;
  for (int i = 0; i < 100; ++i) f.update(make_sample(i * kDt285Hz_ns, kTilted, glm::vec3(0.0f)));
  drivers::ImuSample bad = make_sample(100 * kDt285Hz_ns, kTilted, glm::vec3(0.0f));
  bad.gyr_radps.y = INFINITY;
  EXPECT_FALSE(f.update(bad));
  drivers::ImuSample bad_mag = make_sample(101 * kDt285Hz_ns, kTilted, glm::vec3(0.0f));
  bad_mag.mag_uT.x = NAN;
  EXPECT_TRUE(f.update(bad_mag));
  EXPECT_LT(angle_deg(f.quat_9d(), kTilted), 0.1f);
}

// The 6D output does not depend on the magnetometer (heading is decoupled).
TEST(ImuFilterSynthetic, SixDIsIndependentOfMagnetometer) {
  ImuFilter with_mag;
  ImuFilter without;
  without.set_use_mag(false);
  for (int i = 0; i <= 5 * 285; ++i) {
    const float t = static_cast<float>(i) * 0.0035f;
    const glm::quat truth = glm::normalize(kTilted * glm::angleAxis(0.8f * t, glm::vec3(0, 1, 0)));
    const auto s = make_sample(i * kDt285Hz_ns, truth, glm::vec3(0.0f, 0.8f, 0.0f));
    with_mag.update(s);
    without.update(s);
  }
  EXPECT_LT(angle_deg(with_mag.quat_6d(), without.quat_6d()), 1e-5f);
  EXPECT_TRUE(with_mag.flags().heading_from_mag);
  EXPECT_FALSE(without.flags().heading_from_mag);
}

TEST(ImuFilterSynthetic, RestoredBiasIsUsedAndFlaggedConverged) {
  ImuFilter f;
  EXPECT_FALSE(f.flags().bias_converged);
  f.set_bias(glm::vec3(0.01f, 0.0f, -0.01f), 0.0005f);
  EXPECT_TRUE(f.flags().bias_converged);
  EXPECT_NEAR(f.bias_radps().x, 0.01f, 1e-7f);
  // Used: a still sensor whose gyro reads exactly that bias gives no rate and no heading drift
  // from the first samples on, where a filter without it still turns at the bias.
  const glm::vec3 bias_radps(0.01f, 0.0f, -0.01f);
  ImuFilter restored, fresh;
  restored.set_bias(bias_radps, 0.0005f);
  for (int i = 0; i < 143; ++i) {  // 0.5 s at 285 Hz
    restored.update(make_sample(i * kDt285Hz_ns, glm::quat(1, 0, 0, 0), bias_radps));
    fresh.update(make_sample(i * kDt285Hz_ns, glm::quat(1, 0, 0, 0), bias_radps));
  }
  std::printf("restored bias: rate %.2e rad/s, heading %.4f deg; fresh: rate %.2e, heading %.4f deg\n",
              static_cast<double>(glm::length(restored.angular_rate_radps())),
              static_cast<double>(heading_deg(restored.quat_6d(), glm::quat(1, 0, 0, 0))),
              static_cast<double>(glm::length(fresh.angular_rate_radps())),
              static_cast<double>(heading_deg(fresh.quat_6d(), glm::quat(1, 0, 0, 0))));
  EXPECT_LT(glm::length(restored.angular_rate_radps()), 1e-4f);
  EXPECT_LT(heading_deg(restored.quat_6d(), glm::quat(1, 0, 0, 0)), 0.01f);
  EXPECT_GT(heading_deg(fresh.quat_6d(), glm::quat(1, 0, 0, 0)), 0.05f) << "the contrast: without it the heading drifts";
  // Garbage in: clipped or zeroed, never NaN.
  f.set_bias(glm::vec3(NAN, 1.0f, 0.0f), NAN);
  EXPECT_TRUE(std::isfinite(f.bias_radps().x));
  EXPECT_LE(f.bias_radps().y, 2.0f * 0.0174533f);
}

TEST(ImuFilterSynthetic, StateFitsOneKibibyte) { EXPECT_LE(sizeof(ImuFilter), 1024u); }

}  // namespace
}  // namespace proprio::fusion
