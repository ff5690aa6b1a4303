// The 22 VRM humanoid body bones the solver fills, in parent-before-child order, with
// their parents and the matching OpenXR body-joint index.
//
// OpenXR indices are XrFullBodyJointMETA (XR_META_body_tracking_full_body, a superset of
// XrBodyJointFB's upper body): ROOT 0, HIPS 1, SPINE_LOWER 2, SPINE_MIDDLE 3,
// SPINE_UPPER 4, CHEST 5, NECK 6, HEAD 7, LEFT_SHOULDER 8, LEFT_ARM_UPPER 10,
// LEFT_ARM_LOWER 11, RIGHT_SHOULDER 13, RIGHT_ARM_UPPER 15, RIGHT_ARM_LOWER 16,
// LEFT_HAND_WRIST 19, RIGHT_HAND_WRIST 45, LEFT_UPPER_LEG 70, LEFT_LOWER_LEG 71,
// LEFT_FOOT_ANKLE 73, LEFT_FOOT_BALL 76, RIGHT_UPPER_LEG 77, RIGHT_LOWER_LEG 78,
// RIGHT_FOOT_ANKLE 80, RIGHT_FOOT_BALL 83 (OpenXR 1.1 registry). docs/joints.md has the table.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace proprio::ik {

enum class Bone : std::uint8_t {
  hips = 0,
  spine,
  chest,
  upperChest,
  neck,
  head,
  leftShoulder,
  leftUpperArm,
  leftLowerArm,
  leftHand,
  rightShoulder,
  rightUpperArm,
  rightLowerArm,
  rightHand,
  leftUpperLeg,
  leftLowerLeg,
  leftFoot,
  leftToes,
  rightUpperLeg,
  rightLowerLeg,
  rightFoot,
  rightToes,
};

inline constexpr std::size_t kBoneCount = 22;

struct BoneInfo {
  std::string_view name;     // VRM 1.0 humanoid bone name
  std::int8_t parent;        // index into kBones, -1 for the root (hips)
  std::int16_t openxr_joint; // XrFullBodyJointMETA index, -1 when OpenXR has none
};

inline constexpr std::array<BoneInfo, kBoneCount> kBones{{
    {"hips", -1, 1},
    {"spine", 0, 2},
    {"chest", 1, 4},
    {"upperChest", 2, 5},
    {"neck", 3, 6},
    {"head", 4, 7},
    {"leftShoulder", 3, 8},
    {"leftUpperArm", 6, 10},
    {"leftLowerArm", 7, 11},
    {"leftHand", 8, 19},
    {"rightShoulder", 3, 13},
    {"rightUpperArm", 10, 15},
    {"rightLowerArm", 11, 16},
    {"rightHand", 12, 45},
    {"leftUpperLeg", 0, 70},
    {"leftLowerLeg", 14, 71},
    {"leftFoot", 15, 73},
    {"leftToes", 16, 76},
    {"rightUpperLeg", 0, 77},
    {"rightLowerLeg", 18, 78},
    {"rightFoot", 19, 80},
    {"rightToes", 20, 83},
}};

[[nodiscard]] constexpr std::size_t index(Bone b) noexcept { return static_cast<std::size_t>(b); }

// Every parent precedes its child, so a forward pass over kBones is a valid FK order.
static_assert([] {
  for (std::size_t i = 0; i < kBoneCount; ++i) {
    if (kBones[i].parent >= static_cast<int>(i)) return false;
  }
  return kBones[0].parent == -1;
}());

}  // namespace proprio::ik
