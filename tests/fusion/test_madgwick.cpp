#include <gtest/gtest.h>

#include "proprio/fusion/madgwick.hpp"
#include "synthetic.hpp"

namespace proprio::fusion {
namespace {

const glm::quat kTruth = glm::normalize(glm::angleAxis(0.5f, glm::vec3(0, 1, 0)) *
                                        glm::angleAxis(2.0f, glm::vec3(0, 0, 1)));

TEST(Madgwick, InitialisesFromAccAndMag) {
  const auto s = test::make_sample(0, kTruth, glm::vec3(0.0f));
  EXPECT_LT(test::angle_deg(quat_from_acc_mag(s.acc_mps2, s.mag_uT, true), kTruth), 0.01f);
  // Without the magnetometer only the tilt is defined.
  EXPECT_LT(test::inclination_deg(quat_from_acc_mag(s.acc_mps2, s.mag_uT, false), kTruth), 0.01f);
}

// The truth must be a fixed point of the gradient step. With the x-io factor-2 error in
// bx/bz the magnetic cost does not vanish there and the estimate walks away.
TEST(Madgwick, TruthIsAFixedPointWithMagnetometer) {
  Madgwick m;
  for (int i = 0; i < 2000; ++i) m.update(test::make_sample(std::int64_t{i} * 4'000'000, kTruth, glm::vec3(0.0f)));
  EXPECT_LT(test::angle_deg(m.quat(), kTruth), 0.05f);
}

TEST(Madgwick, ConvergesFromAWrongStart) {
  Madgwick m(MadgwickParams{0.5f});
  // Start 30 deg off in heading and 20 deg in tilt, then feed the truth.
  const glm::quat wrong = glm::normalize(glm::angleAxis(0.52f, glm::vec3(0, 0, 1)) *
                                         glm::angleAxis(0.35f, glm::vec3(1, 0, 0)) * kTruth);
  m.update(test::make_sample(0, wrong, glm::vec3(0.0f)));
  for (int i = 1; i < 5000; ++i) m.update(test::make_sample(std::int64_t{i} * 4'000'000, kTruth, glm::vec3(0.0f)));
  EXPECT_LT(test::angle_deg(m.quat(), kTruth), 0.5f);
}

}  // namespace
}  // namespace proprio::fusion
