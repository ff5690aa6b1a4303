// The C++ -> C contract translation: poses keep x,y,z,w order, the topology carries the VRM
// bone table and a T-pose rest, frames copy joints, devices and flags.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "proprio/daemon/frame_builder.hpp"

namespace {

using proprio::Pose;
using proprio::daemon::build_frame;
using proprio::daemon::build_topology;
using proprio::daemon::from_shm;
using proprio::daemon::to_shm;

TEST(FrameBuilder, PoseRoundTripKeepsXyzwOrder) {
  const Pose p{{1.0f, 2.0f, 3.0f}, glm::normalize(glm::quat(0.5f, 0.1f, 0.2f, 0.3f))};
  const proprio_shm_pose s = to_shm(p, 7u);
  EXPECT_EQ(s.flags, 7u);
  // Every component in its slot: a y/z swap undone by from_shm would pass the round trip.
  EXPECT_FLOAT_EQ(s.position_m[0], 1.0f);
  EXPECT_FLOAT_EQ(s.position_m[1], 2.0f);
  EXPECT_FLOAT_EQ(s.position_m[2], 3.0f);
  EXPECT_FLOAT_EQ(s.orientation_xyzw[0], p.orientation.x);
  EXPECT_FLOAT_EQ(s.orientation_xyzw[1], p.orientation.y);
  EXPECT_FLOAT_EQ(s.orientation_xyzw[2], p.orientation.z);
  EXPECT_FLOAT_EQ(s.orientation_xyzw[3], p.orientation.w);
  const Pose back = from_shm(s);
  EXPECT_FLOAT_EQ(back.position_m.z, 3.0f);
  EXPECT_FLOAT_EQ(back.orientation.w, p.orientation.w);
  EXPECT_FLOAT_EQ(back.orientation.y, p.orientation.y);
}

TEST(FrameBuilder, TopologyHasTheVrmBonesAndATPose) {
  proprio::ik::BodyDimensions body;
  proprio::drivers::DeviceIdentity hmd;
  hmd.name = "index-hmd";
  hmd.product = "Valve Index HMD";
  hmd.vid = 0x28de;
  hmd.pid = 0x2300;
  proprio::daemon::TopologyInput in;
  in.body = &body;
  in.calibration.height_m = 1.8f;
  in.devices[0] = &hmd;
  proprio_shm_topology t{};
  t.seq = 42;  // owned by the writer: must survive
  build_topology(in, t);
  EXPECT_EQ(t.seq, 42u);
  EXPECT_EQ(t.bone_count, 22u);
  EXPECT_STREQ(t.bones[0].name, "hips");
  EXPECT_EQ(t.bones[0].parent, -1);
  EXPECT_STREQ(t.bones[9].name, "leftHand");
  EXPECT_EQ(t.bones[9].parent, 8);
  EXPECT_EQ(t.bones[9].openxr_joint, 19);
  EXPECT_EQ(t.bones[13].openxr_joint, 45);
  EXPECT_FLOAT_EQ(t.height_m, 1.8f);
  EXPECT_EQ(t.device_count, 1u);
  EXPECT_STREQ(t.devices[0].product, "Valve Index HMD");
  // T-pose: hands level with the shoulders, left at -x, right at +x, feet near the floor.
  const float* lh = t.bones[9].rest_model.position_m;
  const float* rh = t.bones[13].rest_model.position_m;
  const float* ls = t.bones[7].rest_model.position_m;
  EXPECT_LT(lh[0], -0.5f);
  EXPECT_GT(rh[0], 0.5f);
  EXPECT_FLOAT_EQ(lh[1], ls[1]);
  EXPECT_LT(t.bones[16].rest_model.position_m[1], 0.15f);
  // rest_local composes back to rest_model along the chain.
  const Pose hand_in_forearm = from_shm(t.bones[9].rest_local);
  const Pose forearm = from_shm(t.bones[8].rest_model);
  EXPECT_NEAR((forearm * hand_in_forearm).position_m.x, lh[0], 1e-5f);
}

TEST(FrameBuilder, FrameCarriesJointsDevicesAndFlags) {
  proprio::ik::BodyOutput body;
  for (std::size_t i = 0; i < proprio::ik::kBoneCount; ++i) {
    body.joints_world[i].position_m = {static_cast<float>(i), 1.0f, 0.0f};
    body.joint_flags[i] = proprio::ik::kJointValid;
  }
  body.posture = proprio::ik::Posture::crouch;
  body.posture_confidence = 0.8f;
  body.calibration.calibrated_at_ns = 5;
  proprio::daemon::DeviceState head;
  head.status = PROPRIO_SHM_DEV_CONNECTED;
  head.sample_time_ns = 123;
  head.T_world_device.position_m = {0.0f, 1.7f, 0.0f};
  proprio::daemon::FrameInput in;
  in.body = &body;
  in.devices[0] = &head;
  in.source_frame = 17;
  proprio_shm_frame f{};
  build_frame(in, f);
  EXPECT_FLOAT_EQ(f.joints[21].position_m[0], 21.0f);
  EXPECT_EQ(f.joints[3].flags, proprio::ik::kJointValid);
  EXPECT_EQ(f.posture_state, PROPRIO_SHM_POSTURE_CROUCH);
  EXPECT_TRUE(f.frame_flags & PROPRIO_SHM_FRAME_CALIBRATED);
  EXPECT_EQ(f.devices[0].status, PROPRIO_SHM_DEV_CONNECTED);
  EXPECT_EQ(f.devices[0].sample_time_ns, 123);
  EXPECT_FLOAT_EQ(f.devices[0].pose.position_m[1], 1.7f);
  EXPECT_EQ(f.devices[1].status, 0u);  // empty slot
  EXPECT_EQ(f.devices[1].topology_index, UINT32_MAX);
  EXPECT_FLOAT_EQ(f.devices[1].pose.orientation_xyzw[3], 1.0f);
  EXPECT_EQ(f.source_frame, 17u);
  in.source_frame = -1;
  build_frame(in, f);
  EXPECT_EQ(f.source_frame, UINT64_MAX);
}

TEST(FrameBuilder, TeleportedIsSetOnlyInTheConfirmFrame) {
  proprio::ik::BodyOutput body;
  body.locomotion.arc_active = true;
  body.locomotion.target_valid = true;
  body.locomotion.arc_point_count = 2;
  body.locomotion.arc_points_m[1] = {1.0f, 0.0f, -3.0f};
  proprio::daemon::FrameInput in;
  in.body = &body;
  proprio_shm_frame f{};
  build_frame(in, f);
  EXPECT_EQ(f.locomotion_flags, PROPRIO_SHM_LOCO_ARC_ACTIVE | PROPRIO_SHM_LOCO_TARGET_VALID);
  EXPECT_EQ(f.arc_point_count, 2u);
  EXPECT_FLOAT_EQ(f.arc_points_m[1][2], -3.0f);
  body.locomotion = proprio::ik::Locomotion{};
  body.locomotion.world_offset.position_m = {1.0f, 0.0f, -3.0f};
  body.locomotion.teleported = true;
  build_frame(in, f);
  EXPECT_EQ(f.locomotion_flags, PROPRIO_SHM_LOCO_TELEPORTED);
  EXPECT_FLOAT_EQ(f.world_offset.position_m[2], -3.0f);
  body.locomotion.teleported = false;  // the next frame keeps the offset, not the flag
  build_frame(in, f);
  EXPECT_EQ(f.locomotion_flags, 0u);
  EXPECT_FLOAT_EQ(f.world_offset.position_m[2], -3.0f);
}

}  // namespace
