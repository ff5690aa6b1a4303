// The body solver's spine: FABRIK from its rest shape each frame, so a walker's spine is not
// left bowed against the travel by last frame's shape.
#include <algorithm>
#include <cstdint>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "proprio/ik/body_solver.hpp"

namespace proprio::ik {
namespace {

// The solver: a walker at 1.4 m/s keeps the spine and chest joints on the pelvis -> neck
// line. Warm-started from the last frame, they trailed it by 2.5-3.5 cm (mocap walkers: 0-1.3).
TEST(Spine, WalkerSpineStaysOnThePelvisNeckLine) {
  BodySolverConfig cfg;
  cfg.head_joint_in_headset_m = glm::vec3(0.0f);
  cfg.right_hand = OffsetFor(ControllerModel::wrist_marker);
  cfg.left_hand = Mirrored(cfg.right_hand);
  cfg.auto_tpose = false;
  BodySolver solver(cfg);
  const BodyDimensions& b = solver.dimensions();
  BodyOutput out;
  glm::vec3 head{0.0f, b.head_joint_height_m, 0.0f};
  float worst_m = 0.0f;
  for (int f = 0; f < 360; ++f) {  // 1 s still, then 3 s forward (-z) at 1.4 m/s, 90 Hz
    const float t = static_cast<float>(f) / 90.0f;
    if (t > 1.0f) head.z -= 1.4f / 90.0f;
    BodyInput in;
    in.t_ns = 1'000'000'000 + static_cast<std::int64_t>(f) * 11'111'111;
    in.head = {{head, glm::quat(1, 0, 0, 0)}, true, false};
    const glm::vec3 hand{0.0f, 0.48f * b.height_m - b.head_joint_height_m, 0.0f};
    in.left_hand = {{head + hand + glm::vec3(-0.2f, 0.0f, 0.0f), glm::quat(1, 0, 0, 0)}, true, false};
    in.right_hand = {{head + hand + glm::vec3(0.2f, 0.0f, 0.0f), glm::quat(1, 0, 0, 0)}, true, false};
    ASSERT_TRUE(solver.Run(in, out));
    if (t < 2.0f) continue;  // at speed
    const glm::vec3 pelvis = out.joints_world[index(Bone::hips)].position_m;
    const glm::vec3 neck = out.joints_world[index(Bone::neck)].position_m;
    const glm::vec3 u = glm::normalize(neck - pelvis);
    for (Bone j : {Bone::spine, Bone::chest, Bone::upperChest}) {
      const glm::vec3 d = out.joints_world[index(j)].position_m - pelvis;
      worst_m = std::max(worst_m, glm::length(d - u * glm::dot(d, u)));
    }
  }
  EXPECT_LT(worst_m, 0.005f);
}

}  // namespace
}  // namespace proprio::ik
