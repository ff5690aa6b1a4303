#include "proprio/ik/naive_placement.hpp"

#include <cmath>

#include "proprio/ik/bone_frames.hpp"
#include "proprio/ik/skeleton_pose.hpp"

namespace proprio::ik {
namespace {
bool Finite(const glm::vec3& v) noexcept {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
bool Finite(const glm::quat& q) noexcept {
  return std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) && std::isfinite(q.w);
}
}  // namespace

bool NaivePlacementJob::Validate() const noexcept {
  if (input == nullptr || body == nullptr || output == nullptr) return false;
  const Pose& h = input->head.pose;
  return input->head.valid && Finite(h.position_m) && Finite(h.orientation) &&
         Finite(head_joint_in_headset_m);
}

bool NaivePlacementJob::Run() const noexcept {
  if (!Validate()) return false;
  const BodyDimensions& b = *body;
  const glm::quat q_head = glm::normalize(input->head.pose.orientation);
  const glm::vec3 head = input->head.pose.transform_point(head_joint_in_headset_m);
  const glm::quat q_yaw = HeadingRotation(HeadingOf(q_head));
  const glm::vec3 right = q_yaw * glm::vec3(1.0f, 0.0f, 0.0f);
  const glm::vec3 fwd = q_yaw * glm::vec3(0.0f, 0.0f, -1.0f);
  const glm::vec3 up{0.0f, 1.0f, 0.0f};

  // Everything hangs from the head joint by the standing height differences.
  const auto below = [&](float height_m) { return head - up * (b.head_joint_height_m - height_m); };
  std::array<glm::vec3, kBoneCount> p{};
  p[index(Bone::hips)] = below(b.pelvis_height_m);
  p[index(Bone::spine)] = below(b.spine_height_m);
  p[index(Bone::chest)] = below(b.chest_height_m);
  p[index(Bone::upperChest)] = below(b.upper_chest_height_m);
  p[index(Bone::neck)] = below(b.neck_height_m);
  p[index(Bone::head)] = head;
  for (int side = 0; side < 2; ++side) {
    const float s = side == 0 ? -1.0f : 1.0f;  // left is -x
    const std::size_t o = side == 0 ? 0 : 4;
    const glm::vec3 shoulder = below(b.neck_height_m - b.shoulder_drop_m) + s * b.shoulder_half_width_m * right;
    p[index(Bone::leftShoulder) + o] = p[index(Bone::upperChest)] + s * b.clavicle_half_width_m * right;
    p[index(Bone::leftUpperArm) + o] = shoulder;
    p[index(Bone::leftLowerArm) + o] = shoulder - up * b.upper_arm_m;
    p[index(Bone::leftHand) + o] = shoulder - up * (b.upper_arm_m + b.forearm_m);
    const glm::vec3 hip = p[index(Bone::hips)] - up * b.hip_drop_m + s * b.hip_half_width_m * right;
    p[index(Bone::leftUpperLeg) + o] = hip;
    p[index(Bone::leftLowerLeg) + o] = hip - up * b.thigh_m;
    p[index(Bone::leftFoot) + o] = hip - up * (b.thigh_m + b.shin_m);
    p[index(Bone::leftToes) + o] = p[index(Bone::leftFoot) + o] + fwd * b.foot_length_m - up * 0.5f * b.ankle_height_m;
  }
  BodyOutput& out = *output;
  WriteJointPoses(p, q_yaw, out);
  out.joints_world[index(Bone::head)].orientation = q_head;
  for (std::size_t i = 0; i < kBoneCount; ++i) out.joint_flags[i] = kJointInferred | kJointValid;
  out.joint_flags[index(Bone::head)] = kJointTracked | kJointValid;
  out.posture = Posture::stand;
  out.posture_confidence = 0.0f;
  return true;
}

}  // namespace proprio::ik
