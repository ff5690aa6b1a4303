// FABRIK: converges on reachable targets with rigid segments and within the bend limit;
// keeps the end exact (root slides) when the target is out of reach.
#include <array>
#include <cmath>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "proprio/ik/fabrik.hpp"

namespace proprio::ik {
namespace {

constexpr std::array<float, 4> kLen{0.12f, 0.12f, 0.12f, 0.14f};

std::array<glm::vec3, 5> Straight() {
  std::array<glm::vec3, 5> p{};
  float y = 1.0f;
  p[0] = {0.0f, y, 0.0f};
  for (std::size_t i = 0; i < 4; ++i) {
    y += kLen[i];
    p[i + 1] = {0.0f, y, 0.0f};
  }
  return p;
}

float MaxBend(const std::array<glm::vec3, 5>& p, const glm::vec3& base) {
  float worst = std::acos(std::clamp(glm::dot(glm::normalize(p[1] - p[0]), base), -1.0f, 1.0f));
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    const glm::vec3 a = glm::normalize(p[i] - p[i - 1]);
    const glm::vec3 b = glm::normalize(p[i + 1] - p[i]);
    worst = std::max(worst, std::acos(std::clamp(glm::dot(a, b), -1.0f, 1.0f)));
  }
  return worst;
}

TEST(Fabrik, ConvergesOnAReachableTarget) {
  auto p = Straight();
  FabrikJob job;
  job.lengths_m = kLen;
  job.root_m = {0.0f, 1.0f, 0.0f};
  job.target_m = {0.0f, 1.42f, -0.2f};  // forward bend, 0.47 m away (chain is 0.50)
  job.max_bend_rad = 0.5f;
  job.max_iterations = 30;
  job.points_m = p;
  ASSERT_TRUE(job.Validate());
  ASSERT_TRUE(job.Run());
  EXPECT_LT(glm::length(p[4] - job.target_m), 1e-3f);
  EXPECT_LT(job.root_error_m, 1e-3f);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(glm::length(p[i + 1] - p[i]), kLen[i], 1e-4f);
  EXPECT_LE(MaxBend(p, {0.0f, 1.0f, 0.0f}), 0.5f + 0.02f);
  EXPECT_LE(job.iterations, 30);
}

TEST(Fabrik, UnreachableTargetKeepsTheEndExact) {
  auto p = Straight();
  FabrikJob job;
  job.lengths_m = kLen;
  job.root_m = {0.0f, 1.0f, 0.0f};
  job.target_m = {0.0f, 1.8f, 0.0f};  // 0.8 m away, chain is 0.5 m
  job.points_m = p;
  ASSERT_TRUE(job.Run());
  EXPECT_LT(glm::length(p[4] - job.target_m), 1e-4f);
  EXPECT_NEAR(job.root_error_m, 0.3f, 1e-3f);  // the root slid up by the shortfall
}

TEST(Fabrik, RejectsBadChains) {
  std::array<glm::vec3, 3> p{};
  std::array<float, 1> wrong{0.1f};
  FabrikJob job;
  job.lengths_m = wrong;
  job.points_m = p;
  EXPECT_FALSE(job.Validate());
  EXPECT_FALSE(job.Run());
}

}  // namespace
}  // namespace proprio::ik
