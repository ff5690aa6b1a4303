// Built-in scenarios: plausible bodies for any height, smooth, labelled, looping.
#include <gtest/gtest.h>

#include "proprio/drivers/fake/scenarios.hpp"

using namespace proprio::drivers::fake;

TEST(Scenarios, EveryNameBuildsAndStartsInACalibrationTpose) {
  ASSERT_FALSE(scenario_names().empty());
  for (std::string_view name : scenario_names()) {
    std::string error;
    auto src = make_scenario(name, 1.75f, error);
    ASSERT_TRUE(src) << name << ": " << error;
    BodyTruth t;
    ASSERT_TRUE(src->sample(1'000'000'000, t)) << name;
    EXPECT_NEAR(t.T_world_head.position_m.y, 0.936f * 1.75f, 0.02f) << name;
    EXPECT_NEAR(t.T_world_left.position_m.y, 0.818f * 1.75f, 0.01f) << name;  // arms horizontal
    EXPECT_NEAR(t.T_world_right.position_m.x - t.T_world_left.position_m.x, 1.75f * (1.0f - 0.108f), 0.01f) << name;
    EXPECT_FALSE(src->sample(-1, t));
  }
}

TEST(Scenarios, UnknownNameAndBadHeightAreRefused) {
  std::string error;
  EXPECT_FALSE(make_scenario("moonwalk", 1.75f, error));
  EXPECT_NE(error.find("moonwalk"), std::string::npos);
  EXPECT_FALSE(make_scenario("idle", 0.1f, error));
  EXPECT_NE(error.find("height"), std::string::npos);
}

TEST(Scenarios, ScaleWithHeight) {
  std::string error;
  auto small = make_scenario("tpose", 1.50f, error);
  auto tall = make_scenario("tpose", 2.00f, error);
  BodyTruth a, b;
  ASSERT_TRUE(small->sample(0, a));
  ASSERT_TRUE(tall->sample(0, b));
  EXPECT_NEAR(b.T_world_head.position_m.y / a.T_world_head.position_m.y, 2.0f / 1.5f, 0.01f);
}

// Demo: the crouch segment lowers the head and is labelled crouch; lean tilts the head
// forward; step travels; and the loop comes back to where it started.
TEST(Scenarios, DemoScriptShowsEachPostureWithItsLabel) {
  std::string error;
  auto demo = make_scenario("demo", 1.75f, error);
  ASSERT_TRUE(demo);
  auto at = [&](double s) {
    BodyTruth t;
    EXPECT_TRUE(demo->sample(static_cast<std::int64_t>(s * 1e9), t));
    return t;
  };
  const BodyTruth stand = at(2.0 + 3.9);
  const BodyTruth crouch = at(2.0 + 4.0 + 3.0);
  const BodyTruth lean = at(2.0 + 10.0 + 3.0);
  const BodyTruth step = at(2.0 + 16.0 + 1.0);
  EXPECT_EQ(stand.posture, Posture::stand);
  EXPECT_EQ(crouch.posture, Posture::crouch);
  EXPECT_LT(crouch.T_world_head.position_m.y, stand.T_world_head.position_m.y - 0.3f);
  EXPECT_EQ(lean.posture, Posture::lean);
  EXPECT_LT(lean.T_world_head.position_m.z, stand.T_world_head.position_m.z - 0.3f);
  EXPECT_EQ(step.posture, Posture::step);
  const BodyTruth loop_a = at(2.0 + 1.5);
  const BodyTruth loop_b = at(2.0 + 28.0 + 1.5);
  EXPECT_NEAR(glm::length(loop_a.T_world_head.position_m - loop_b.T_world_head.position_m), 0.0f, 1e-4f);
}

// No teleports: between 1 ms samples no device moves faster than a person can (5 m/s) or
// turns faster than 20 rad/s.
TEST(Scenarios, MotionIsContinuousIncludingLoopSeams) {
  ASSERT_FALSE(scenario_names().empty());
  for (std::string_view name : scenario_names()) {
    std::string error;
    auto src = make_scenario(name, 1.75f, error);
    BodyTruth prev, cur;
    ASSERT_TRUE(src->sample(0, prev));
    const std::int64_t end = 2 * src->duration_ns() + 1'000'000'000;
    for (std::int64_t t = 1'000'000; t < end; t += 1'000'000) {
      ASSERT_TRUE(src->sample(t, cur));
      for (auto m : {&BodyTruth::T_world_head, &BodyTruth::T_world_left, &BodyTruth::T_world_right})
      {
        ASSERT_LT(glm::length((cur.*m).position_m - (prev.*m).position_m), 0.005f) << name << " at t=" << t;
        const glm::quat d = glm::conjugate((prev.*m).orientation) * (cur.*m).orientation;
        ASSERT_LT(2.0f * glm::length(glm::vec3{d.x, d.y, d.z}), 0.02f) << name << " turns too fast at t=" << t;
      }
      prev = cur;
    }
  }
}

#include "proprio/drivers/fake/motion_factory.hpp"

TEST(MotionFactory, ScenarioNamesBvhPathsAndErrors) {
  std::string error;
  auto demo = make_motion_source("", 1.75f, error);
  ASSERT_TRUE(demo) << error;
  EXPECT_TRUE(demo->loops());
  EXPECT_TRUE(make_motion_source("walk", 1.6f, error)) << error;
  EXPECT_FALSE(make_motion_source("/nonexistent/clip.BVH", 1.75f, error));
  EXPECT_NE(error.find("cannot open"), std::string::npos) << error;
  EXPECT_FALSE(make_motion_source("jump", 1.75f, error));
  EXPECT_NE(error.find("unknown fake scenario"), std::string::npos) << error;
}
