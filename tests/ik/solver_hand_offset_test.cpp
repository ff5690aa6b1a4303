// Every controller model's hand offset, through the whole solver: the published hand joint
// (the wrist) lands where the model's offset puts it in the controller's frame, on both
// hands (the left one mirrored), and each model puts it somewhere else.
#include <array>
#include <string>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "proprio/ik/body_solver.hpp"

namespace proprio::ik {
namespace {

struct ModelCase {
  ControllerModel model;
  const char* name;
};

class HandOffsetModel : public ::testing::TestWithParam<ModelCase> {};

// Controllers in front of the hips, within reach, pointing forward and a little down and
// rolled, so every component of the offset shows in the world.
const Pose kRightDevice{{0.22f, 1.05f, -0.28f},
                        glm::normalize(glm::angleAxis(-0.3f, glm::vec3(1, 0, 0)) *
                                       glm::angleAxis(0.2f, glm::vec3(0, 0, 1)))};
const Pose kLeftDevice{{-0.22f, 1.05f, -0.28f},
                       glm::normalize(glm::angleAxis(-0.3f, glm::vec3(1, 0, 0)) *
                                      glm::angleAxis(-0.2f, glm::vec3(0, 0, 1)))};

BodyOutput Solve(const HandOffset& left, const HandOffset& right) {
  BodySolverConfig cfg;
  cfg.auto_tpose = false;
  BodySolver solver(cfg);
  solver.SetHandOffsets(left, right);
  BodyOutput out;
  for (int f = 0; f < 30; ++f) {
    BodyInput in;
    in.t_ns = 1'000'000'000 + f * 11'111'111;
    in.head = {{glm::vec3(0.0f, 1.65f, 0.0f), glm::quat(1, 0, 0, 0)}, true, false};
    in.left_hand = {kLeftDevice, true, false};
    in.right_hand = {kRightDevice, true, false};
    EXPECT_TRUE(solver.Run(in, out));
  }
  return out;
}

TEST_P(HandOffsetModel, WristLandsWhereTheOffsetSays) {
  const HandOffset right = OffsetFor(GetParam().model);
  const HandOffset left = Mirrored(right);
  const BodyOutput out = Solve(left, right);
  const glm::vec3 right_wrist = kRightDevice.transform_point(right.wrist_in_device_m);
  const glm::vec3 left_wrist = kLeftDevice.transform_point(left.wrist_in_device_m);
  EXPECT_LT(glm::length(out.joints_world[index(Bone::rightHand)].position_m - right_wrist), 1e-3f);
  EXPECT_LT(glm::length(out.joints_world[index(Bone::leftHand)].position_m - left_wrist), 1e-3f);
  // Mirrored: the same offset with x negated.
  EXPECT_FLOAT_EQ(left.wrist_in_device_m.x, -right.wrist_in_device_m.x);
  EXPECT_FLOAT_EQ(left.wrist_in_device_m.z, right.wrist_in_device_m.z);
  // Any other model would have put it elsewhere (the offsets are per model, not one).
  for (const ControllerModel other : {ControllerModel::wrist_marker, ControllerModel::valve_index,
                                      ControllerModel::oculus_touch, ControllerModel::vive_wand,
                                      ControllerModel::ps_move, ControllerModel::joycon}) {
    if (other == GetParam().model) continue;
    const glm::vec3 w = kRightDevice.transform_point(OffsetFor(other).wrist_in_device_m);
    EXPECT_GT(glm::length(w - right_wrist), 0.01f) << "same wrist as model " << static_cast<int>(other);
  }
}

INSTANTIATE_TEST_SUITE_P(Models, HandOffsetModel,
                         ::testing::Values(ModelCase{ControllerModel::wrist_marker, "wrist_marker"},
                                           ModelCase{ControllerModel::valve_index, "valve_index"},
                                           ModelCase{ControllerModel::oculus_touch, "oculus_touch"},
                                           ModelCase{ControllerModel::vive_wand, "vive_wand"},
                                           ModelCase{ControllerModel::ps_move, "ps_move"},
                                           ModelCase{ControllerModel::joycon, "joycon"}),
                         [](const ::testing::TestParamInfo<ModelCase>& i) { return std::string(i.param.name); });

// The public facts behind the two new models (hand_offset.cpp cites them).
TEST(HandOffsetFacts, MoveWristIsBehindTheGripNineCentimetresBelowTheSphere) {
  const HandOffset o = OffsetFor(ControllerModel::ps_move);
  EXPECT_GT(o.wrist_in_device_m.z, 0.09f);   // behind the finger tube, which is 9 cm behind the sphere
  EXPECT_LT(o.wrist_in_device_m.z, 0.20f);   // and not past the end of a 20 cm controller
  EXPECT_LT(o.wrist_in_device_m.y, 0.0f);    // below the handle's axis (the forearm is below it)
  EXPECT_NEAR(glm::length(o.forearm_in_device), 1.0f, 1e-5f);
}

TEST(HandOffsetFacts, ParserNamesChooseTheModel) {
  EXPECT_EQ(ControllerModelFor("index-controller"), ControllerModel::valve_index);
  EXPECT_EQ(ControllerModelFor("watchman-index-controller"), ControllerModel::valve_index);  // wireless
  EXPECT_EQ(ControllerModelFor("watchman-vive-wand"), ControllerModel::vive_wand);
  EXPECT_EQ(ControllerModelFor("psmove-zcm1"), ControllerModel::ps_move);
  EXPECT_EQ(ControllerModelFor("psmove-zcm2"), ControllerModel::ps_move);
  EXPECT_EQ(ControllerModelFor("joycon-left"), ControllerModel::joycon);
  EXPECT_EQ(ControllerModelFor("joycon-right"), ControllerModel::joycon);
  EXPECT_FALSE(ControllerModelFor("index-hmd").has_value());
  EXPECT_FALSE(ControllerModelFor("ds4-bt").has_value());
}

}  // namespace
}  // namespace proprio::ik
