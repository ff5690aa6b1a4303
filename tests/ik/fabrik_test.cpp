// FABRIK: converges on reachable targets with rigid segments and within the bend limit;
// keeps the end exact and the limits (root slides) when the target is out of reach; a rest start forgets
// the last shape and bows the way it is asked to.
#include <array>
#include <cmath>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "proprio/ik/fabrik.hpp"
#include "proprio_test/worst.hpp"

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
    worst = proprio::test::WorseOf(worst, std::acos(std::clamp(glm::dot(a, b), -1.0f, 1.0f)));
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
  // It stopped on the tolerance, not on the cap.
  EXPECT_GT(job.iterations, 0);
  EXPECT_LT(job.iterations, job.max_iterations);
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

// A target the limits cannot reach (at the chain's full length but 90 deg off the root
// direction, with 4 x 0.3 rad of bend available): the end is still exact and every bend
// stays within the limit (the chain is translated onto the target); only the root slides.
// The old last backward pass re-aimed the segments and bent them past the limit.
TEST(Fabrik, UnreachableWithinTheLimitsKeepsTheEndAndTheLimits) {
  auto p = Straight();
  FabrikJob job;
  job.lengths_m = kLen;
  job.root_m = {0.0f, 1.0f, 0.0f};
  job.target_m = {0.5f, 1.0f, 0.0f};
  job.max_bend_rad = 0.3f;
  job.start_at_rest = true;
  job.points_m = p;
  ASSERT_TRUE(job.Run());
  EXPECT_LT(glm::length(p[4] - job.target_m), 1e-5f) << "the end is exact";
  EXPECT_LE(MaxBend(p, {0.0f, 1.0f, 0.0f}), 0.3f + 1e-3f) << "and the limits hold";
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(glm::length(p[i + 1] - p[i]), kLen[i], 1e-4f);
  EXPECT_GT(job.root_error_m, 0.05f) << "the root slid instead";
  EXPECT_NEAR(glm::length(p[0] - job.root_m), job.root_error_m, 1e-6f);
}

// Largest distance of the inner points from the root -> end line.
float MaxOffLine(const std::array<glm::vec3, 5>& p) {
  const glm::vec3 u = glm::normalize(p[4] - p[0]);
  float worst = 0.0f;
  for (std::size_t i = 1; i < 4; ++i) {
    const glm::vec3 d = p[i] - p[0];
    worst = proprio::test::WorseOf(worst, glm::length(d - u * glm::dot(d, u)));
  }
  return worst;
}

// A chain whose target sits at its full length (the spine of an upright body) can only be
// straight, but FABRIK converges slowly there: started from last frame's shape (here the
// body moved 3 cm forward since), the old bow survives the iterations.
TEST(Fabrik, StraightStartForgetsTheLastShape) {
  auto solve = [](bool straight, std::array<glm::vec3, 5>& p) {
    p = Straight();
    for (auto& q : p) q.z += 0.03f;  // last frame's chain, 3 cm behind
    FabrikJob job;
    job.lengths_m = kLen;
    job.root_m = {0.0f, 1.0f, 0.0f};
    job.target_m = {0.0f, 1.5f, 0.0f};  // exactly the chain's length away
    job.start_at_rest = straight;
    job.points_m = p;
    EXPECT_TRUE(job.Run());
    EXPECT_LT(glm::length(p[4] - job.target_m), 1e-4f);
    return job.root_error_m;
  };
  std::array<glm::vec3, 5> p{}, old{};
  EXPECT_LT(solve(true, p), 1e-3f) << "the root stays where it was asked to be";
  EXPECT_LT(MaxOffLine(p), 1e-3f);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(glm::length(p[i + 1] - p[i]), kLen[i], 1e-4f);
  solve(false, old);
  EXPECT_GT(MaxOffLine(old), 0.01f) << "the warm start keeps a bow (the test's contrast)";
}

// A target nearer than the chain's length: the rest start is an arc bowed towards the side
// asked for, so the solve keeps the root and bends that way (a straight start cannot bend:
// every pass keeps the points on the line, and the root slides instead).
TEST(Fabrik, RestStartBowsTowardsTheBowDirection) {
  for (float side : {1.0f, -1.0f}) {
    std::array<glm::vec3, 5> p{};
    for (auto& q : p) q = glm::vec3(0.3f, 0.2f, -0.1f);  // any last shape
    FabrikJob job;
    job.lengths_m = kLen;
    job.root_m = {0.0f, 1.0f, 0.0f};
    job.target_m = {0.0f, 1.48f, 0.0f};  // 2 cm nearer than the chain's 0.50 m
    job.start_at_rest = true;
    job.bow_direction = {0.0f, 0.0f, side};
    job.points_m = p;
    ASSERT_TRUE(job.Run());
    EXPECT_LT(glm::length(p[4] - job.target_m), 1e-4f);
    EXPECT_LT(job.root_error_m, 1e-3f) << "the root stays";
    for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(glm::length(p[i + 1] - p[i]), kLen[i], 1e-3f);
    for (std::size_t i = 1; i < 4; ++i) {
      EXPECT_GT(side * p[i].z, 0.02f) << "joint " << i << " bows towards the side asked for";
      EXPECT_NEAR(p[i].x, 0.0f, 1e-4f);
    }
  }
}

// A bow hint along the chord says nothing about the side: the start still bends (some
// perpendicular), so the root stays and the end is exact.
TEST(Fabrik, RestStartWithAHintAlongTheChordStillBends) {
  std::array<glm::vec3, 5> p{};
  FabrikJob job;
  job.lengths_m = kLen;
  job.root_m = {0.0f, 1.0f, 0.0f};
  job.target_m = {0.0f, 1.48f, 0.0f};
  job.start_at_rest = true;
  job.bow_direction = {0.0f, 2.0f, 0.0f};
  job.points_m = p;
  ASSERT_TRUE(job.Run());
  EXPECT_LT(glm::length(p[4] - job.target_m), 1e-4f);
  EXPECT_LT(job.root_error_m, 1e-3f);
  EXPECT_GT(MaxOffLine(p), 0.02f);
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
