#include <cmath>

#include <gtest/gtest.h>

#include "proprio/fusion/fast_math.hpp"
#include "proprio_test/worst.hpp"

namespace proprio::fusion {
namespace {

TEST(FastMath, Atan2MatchesLibmEverywhere) {
  float worst = 0.0f;
  for (int i = 0; i < 3600; ++i) {
    const float a = static_cast<float>(i) * 0.1f * kDegToRad - kPi;
    for (const float r : {1e-3f, 1.0f, 50.0f}) {
      const float y = r * std::sin(a);
      const float x = r * std::cos(a);
      const float err = std::fabs(wrap_pi(fast_atan2(y, x) - std::atan2(y, x)));
      worst = proprio::test::WorseOf(worst, err);
    }
  }
  EXPECT_LT(worst, 2e-5f);
  EXPECT_EQ(fast_atan2(0.0f, 0.0f), 0.0f);
}

TEST(FastMath, RotvecToQuatMatchesAngleAxisSmallAndLarge) {
  for (const float angle : {0.0f, 1e-4f, 0.05f, 0.29f, 0.31f, 2.0f, 3.1f}) {
    const glm::vec3 axis = glm::normalize(glm::vec3(0.3f, -0.5f, 0.8f));
    const glm::quat q = quat_from_rotvec(axis * angle);
    const glm::quat ref = glm::angleAxis(angle, axis);
    EXPECT_NEAR(q.w, ref.w, 1e-6f) << angle;
    EXPECT_NEAR(q.x, ref.x, 1e-6f) << angle;
    EXPECT_NEAR(q.y, ref.y, 1e-6f) << angle;
    EXPECT_NEAR(q.z, ref.z, 1e-6f) << angle;
  }
}

TEST(FastMath, DegenerateQuaternionBecomesIdentity) {
  // Identity is all four components, not just w.
  for (const glm::quat& in : {glm::quat(0.0f, 0.0f, 0.0f, 0.0f), glm::quat(NAN, 0.0f, 0.0f, 0.0f)}) {
    const glm::quat q = normalized_or_identity(in);
    EXPECT_EQ(q.w, 1.0f);
    EXPECT_EQ(q.x, 0.0f);
    EXPECT_EQ(q.y, 0.0f);
    EXPECT_EQ(q.z, 0.0f);
  }
}

}  // namespace
}  // namespace proprio::fusion
