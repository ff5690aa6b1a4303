// Sensor synthesis: what a real chip would read for a known motion.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "proprio/drivers/fake/device_streams.hpp"
#include "proprio/drivers/fake/imu_synth.hpp"
#include "proprio/drivers/fake/scenarios.hpp"

using namespace proprio::drivers::fake;
using proprio::Pose;

namespace {

// A device spinning about one world axis at a constant rate, standing still otherwise.
class Spinner final : public MotionSource {
 public:
  Spinner(glm::vec3 axis, float rate_radps) : axis_(glm::normalize(axis)), rate_(rate_radps) {}
  bool sample(std::int64_t t_ns, BodyTruth& out) const noexcept override {
    if (t_ns < 0) return false;
    const float angle = rate_ * static_cast<float>(static_cast<double>(t_ns) * 1e-9);
    out = BodyTruth{};
    out.T_world_head = {{0.0f, 1.6f, 0.0f}, glm::angleAxis(angle, axis_)};
    return true;
  }
  std::int64_t duration_ns() const noexcept override { return 60'000'000'000; }

 private:
  glm::vec3 axis_;
  float rate_;
};

ImuModel ideal(ImuModel m) {
  m.acc.bias = m.gyr.bias = m.mag.bias = glm::vec3{0.0f};
  m.acc.noise_sigma = m.gyr.noise_sigma = m.mag.noise_sigma = 0.0f;
  return m;
}

SynthSample run(const MotionSource& motion, BodyPart part, const ImuModel& model, std::int64_t t_ns,
                std::mt19937_64* rng = nullptr) {
  SynthSample s;
  ImuSynthJob job;
  job.motion = &motion;
  job.part = part;
  job.model = &model;
  job.t_ns = t_ns;
  job.rng = rng;
  job.out = &s;
  EXPECT_TRUE(job.Validate());
  EXPECT_TRUE(job.Run());
  return s;
}

double angle_deg(const glm::quat& a, const glm::quat& b) {
  const glm::quat d = glm::conjugate(a) * b;
  return 2.0 * std::asin(std::min(1.0f, glm::length(glm::vec3{d.x, d.y, d.z}))) * 180.0 / std::numbers::pi;
}

// Integrates the synthesised gyro (trapezoid) from the true start orientation of the chip
// and returns the angle to the true end orientation.
double gyro_drift_deg(const MotionSource& motion, BodyPart part, const ImuModel& model, std::int64_t t0,
                      std::int64_t t1, std::int64_t dt, bool use_reading) {
  BodyTruth truth;
  motion.sample(t0, truth);
  glm::quat q = (device_pose(truth, part) * model.T_device_imu).orientation;
  glm::vec3 w_prev = run(motion, part, model, t0).truth.gyr_radps;
  for (std::int64_t t = t0 + dt; t <= t1; t += dt) {
    const SynthSample s = run(motion, part, model, t);
    const glm::vec3 w = use_reading ? s.reading.gyr_radps : s.truth.gyr_radps;
    const glm::vec3 rv = 0.5f * (w + w_prev) * static_cast<float>(static_cast<double>(dt) * 1e-9);
    const float a = glm::length(rv);
    if (a > 0.0f) q = glm::normalize(q * glm::angleAxis(a, rv / a));
    w_prev = w;
  }
  motion.sample(t1, truth);
  return angle_deg(q, (device_pose(truth, part) * model.T_device_imu).orientation);
}

}  // namespace

TEST(ImuSynth, GyroIntegratesBackToTheTrueOrientation) {
  std::string error;
  for (const char* name : {"turn", "wave", "walk"}) {
    auto motion = make_scenario(name, 1.75f, error);
    ASSERT_TRUE(motion) << error;
    for (BodyPart part : {BodyPart::head, BodyPart::right_hand}) {
      const ImuModel m = ideal(part == BodyPart::head ? index_hmd_model() : index_controller_model());
      // 10 s of motion at 1 kHz from the end of the T-pose, exact and quantised readings.
      const double exact = gyro_drift_deg(*motion, part, m, 2'000'000'000, 12'000'000'000, 1'000'000, false);
      const double quantised = gyro_drift_deg(*motion, part, m, 2'000'000'000, 12'000'000'000, 1'000'000, true);
      EXPECT_LT(exact, 0.5) << name;
      EXPECT_LT(quantised, 1.0) << name;
    }
  }
}

TEST(ImuSynth, GyroOfAConstantSpinIsThatRateInChipAxes) {
  const Spinner spin({0.0f, 1.0f, 0.0f}, 2.0f);
  const ImuModel m = ideal(index_hmd_model());
  const SynthSample s = run(spin, BodyPart::head, m, 5'000'000'000);
  // World +Y spin seen from the chip: R_imu_world * (0, 2, 0).
  BodyTruth t;
  spin.sample(5'000'000'000, t);
  const glm::quat q_imu_world = glm::conjugate((t.T_world_head * m.T_device_imu).orientation);
  const glm::vec3 expect = q_imu_world * glm::vec3{0.0f, 2.0f, 0.0f};
  EXPECT_NEAR(glm::length(s.truth.gyr_radps - expect), 0.0f, 1e-3f);
}

TEST(ImuSynth, AccelAtRestIsGravityAlongSensorUp) {
  std::string error;
  auto still = make_scenario("tpose", 1.75f, error);
  ImuModel m = ideal(index_hmd_model());
  m.T_device_imu = Pose{};  // chip axes = device axes: up is +Y
  const SynthSample s = run(*still, BodyPart::head, m, 1'000'000'000);
  EXPECT_NEAR(s.truth.acc_mps2.x, 0.0f, 1e-3f);
  EXPECT_NEAR(s.truth.acc_mps2.y, 9.80665f, 1e-3f);
  EXPECT_NEAR(s.truth.acc_mps2.z, 0.0f, 1e-3f);
  EXPECT_NEAR(glm::length(s.truth.gyr_radps), 0.0f, 1e-5f);
  // The real (tilted) controller mounting: still |g|, pointing along the chip's view of up.
  const ImuModel c = ideal(index_controller_model());
  const SynthSample r = run(*still, BodyPart::right_hand, c, 1'000'000'000);
  EXPECT_NEAR(glm::length(r.truth.acc_mps2), 9.80665f, 1e-3f);
  EXPECT_NEAR(glm::length(r.truth.acc_mps2 - glm::conjugate(c.T_device_imu.orientation) * glm::vec3{0, 9.80665f, 0}),
              0.0f, 1e-3f);
}

TEST(ImuSynth, MagnetometerSeesTheEarthFieldWithItsDip) {
  std::string error;
  auto still = make_scenario("tpose", 1.75f, error);
  const ImuModel m = ideal(psmove_zcm1_model());
  const SynthSample s = run(*still, BodyPart::left_hand, m, 1'000'000'000);
  ASSERT_TRUE(s.truth.has_mag);
  EXPECT_NEAR(glm::length(s.truth.mag_uT), 48.0f, 1e-3f);
  const glm::vec3 world = m.T_device_imu.orientation * s.truth.mag_uT;  // hand is level at the T-pose
  EXPECT_NEAR(std::atan2(-world.y, -world.z) * 180.0f / std::numbers::pi_v<float>, 60.0f, 0.01f);
  EXPECT_NEAR(s.reading.mag_uT.x, s.truth.mag_uT.x, 0.151f);  // 0.3 uT counts
}

TEST(ImuSynth, ReadingsAreWholeCountsAndClipAtTheRange) {
  const Spinner fast({0.0f, 0.0f, 1.0f}, 50.0f);  // beyond +-2000 deg/s = 34.9 rad/s
  const ImuModel m = ideal(index_hmd_model());
  const SynthSample s = run(fast, BodyPart::head, m, 1'000'000'000);
  EXPECT_TRUE(s.clipped);
  bool at_limit = false;
  for (int i = 0; i < 3; ++i) {
    const float counts = s.reading.gyr_radps[i] / m.gyr.lsb;
    EXPECT_NEAR(counts, std::round(counts), 1e-3f);
    EXPECT_LE(std::abs(s.gyr_counts[static_cast<std::size_t>(i)]), 32768);
    at_limit = at_limit || std::abs(s.gyr_counts[static_cast<std::size_t>(i)]) >= 32767;
  }
  EXPECT_TRUE(at_limit);
  const Spinner slow({0.0f, 0.0f, 1.0f}, 1.0f);
  const SynthSample q = run(slow, BodyPart::head, m, 1'000'000'000);
  EXPECT_FALSE(q.clipped);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LE(std::abs(q.reading.gyr_radps[i] - q.truth.gyr_radps[i]), 0.5f * m.gyr.lsb + 1e-6f);
    EXPECT_LE(std::abs(q.reading.acc_mps2[i] - q.truth.acc_mps2[i]), 0.5f * m.acc.lsb + 1e-5f);
  }
}

TEST(ImuSynth, BiasAndNoiseHaveTheConfiguredStatistics) {
  std::string error;
  auto still = make_scenario("tpose", 1.75f, error);
  const ImuModel m = index_hmd_model();
  std::mt19937_64 rng(42);
  const int n = 4000;
  glm::dvec3 sum{0.0}, sum2{0.0};
  for (int k = 0; k < n; ++k) {
    const SynthSample s = run(*still, BodyPart::head, m, 100'000'000 + k * 250'000, &rng);
    const glm::dvec3 e = glm::dvec3(s.reading.gyr_radps - s.truth.gyr_radps);
    sum += e;
    sum2 += e * e;
  }
  const glm::dvec3 mean = sum / double(n);
  const glm::dvec3 sd = glm::sqrt(sum2 / double(n) - mean * mean);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(mean[i], m.gyr.bias[i], 4.0 * m.gyr.noise_sigma / std::sqrt(double(n)) + 0.5 * m.gyr.lsb);
    // Noise plus quantisation (uniform, lsb^2/12).
    const double expect_sd = std::sqrt(double(m.gyr.noise_sigma) * m.gyr.noise_sigma + m.gyr.lsb * m.gyr.lsb / 12.0);
    EXPECT_NEAR(sd[i], expect_sd, 0.1 * expect_sd);
  }
}

TEST(ImuSynth, DeterministicForASeed) {
  std::string error;
  auto motion = make_scenario("demo", 1.75f, error);
  auto bytes = [&](std::uint64_t seed) {
    StreamOptions o;
    o.seed = seed;
    IndexReportSource src(*motion, BodyPart::head, index_hmd_model(), IndexStreamConfig{}, o);
    std::vector<std::uint8_t> all;
    FakeReport r;
    for (int k = 0; k < 2000 && src.next(r); ++k) all.insert(all.end(), r.bytes.begin(), r.bytes.begin() + static_cast<long>(r.size));
    return all;
  };
  const auto a = bytes(7);
  EXPECT_EQ(a, bytes(7));
  EXPECT_NE(a, bytes(8));
  EXPECT_EQ(a.size(), 2000u * 52u);
}

TEST(ImuSynth, InvalidJobIsRefusedNotCrashed) {
  ImuSynthJob job;
  EXPECT_FALSE(job.Validate());
  EXPECT_FALSE(job.Run());
  std::string error;
  auto clip_like = make_scenario("idle", 1.75f, error);
  const ImuModel m = index_hmd_model();
  SynthSample s;
  job.motion = clip_like.get();
  job.model = &m;
  job.out = &s;
  job.t_ns = -5;
  EXPECT_FALSE(job.Run());
}

// A magnet near the left hand bends the magnetometer reading; far away it does not.
TEST(ImuSynth, LocalMagnetDisturbsTheMagnetometerNearIt) {
  std::string error;
  auto still = make_scenario("tpose", 1.75f, error);
  BodyTruth t;
  ASSERT_TRUE(still->sample(1'000'000'000, t));
  const ImuModel m = ideal(psmove_zcm1_model());
  auto mag_with = [&](const EarthField& f) {
    SynthSample s;
    ImuSynthJob job;
    job.motion = still.get();
    job.part = BodyPart::left_hand;
    job.model = &m;
    job.field = f;
    job.t_ns = 1'000'000'000;
    job.out = &s;
    EXPECT_TRUE(job.Run());
    return s.truth.mag_uT;
  };
  EarthField clean;
  EarthField near = clean;
  const glm::vec3 chip = (t.T_world_left * m.T_device_imu).position_m;
  near.magnet_position_m = chip + glm::vec3{0.0f, -0.3f, 0.0f};  // 30 cm below the hand
  near.magnet_moment_uT_m3 = {0.0f, 0.1f, 0.0f};
  EarthField far = near;
  far.magnet_position_m = chip + glm::vec3{0.0f, -30.0f, 0.0f};
  const glm::vec3 world_delta = m.T_device_imu.orientation * (mag_with(near) - mag_with(clean));
  // On the dipole axis: B = 2 m / d^3 = 0.2 / 0.027 = 7.4 uT along +Y.
  EXPECT_NEAR(world_delta.y, 0.2f / 0.027f, 0.05f);
  EXPECT_NEAR(glm::length(mag_with(far) - mag_with(clean)), 0.0f, 1e-3f);
}
