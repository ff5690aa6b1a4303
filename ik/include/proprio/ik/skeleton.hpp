// Body proportions of the avatar: segment lengths from stature and arm span.
//
// Ratios of stature H follow the Drillis & Contini anthropometric table (Winter,
// "Biomechanics and Motor Control of Human Movement", fig. 4.1: eyes 0.936 H, shoulder
// 0.818 H, upper arm 0.186 H, forearm 0.146 H, thigh 0.245 H, shank 0.246 H), adjusted to
// the joint placement of mocap rigs (the head joint sits at the skull base, ~0.91 H).
#pragma once

#include "proprio/ik/body_io.hpp"

namespace proprio::ik {

// Heights are of the standing, upright body above the floor; widths are lateral offsets.
struct BodyDimensions {
  float height_m = 1.75f;            // stature, crown to floor
  float head_joint_height_m = 1.59f;  // skull base
  float neck_height_m = 1.52f;
  float upper_chest_height_m = 1.40f;
  float chest_height_m = 1.29f;
  float spine_height_m = 1.17f;
  float pelvis_height_m = 1.02f;     // hips bone
  float hip_drop_m = 0.02f;          // hips bone -> femur head, downwards
  float hip_half_width_m = 0.09f;    // pelvis centre -> femur head, lateral
  float thigh_m = 0.43f;
  float shin_m = 0.43f;
  float ankle_height_m = 0.08f;      // ankle joint above the floor
  float foot_length_m = 0.15f;       // ankle -> ball of the foot, forward
  float shoulder_drop_m = 0.07f;     // neck -> upper-arm root, downwards
  float shoulder_half_width_m = 0.17f;
  float shoulder_back_m = 0.035f;    // upper-arm root behind the spine's line (torso frame)
  float clavicle_half_width_m = 0.04f;  // upper chest -> shoulder (clavicle) bone, lateral
  float upper_arm_m = 0.30f;
  float forearm_m = 0.24f;
};

// Nominal stature ratios (see the header comment). Exposed so calibration and tests agree.
inline constexpr float kHeadJointOverStature = 0.91f;
inline constexpr float kEyeOverStature = 0.936f;  // eye-to-crown offset = (1 - 0.936) H

// Builds the model for a user of `height_m` stature whose T-pose wrist-to-wrist span is
// `wrist_span_m`: scale everything by height, then scale upper and lower arm by the same
// factor so the modelled span matches (the paper's two-step scaling). Non-finite or
// implausible inputs fall back to the 1.75 m default body (never throws).
[[nodiscard]] BodyDimensions MakeBodyDimensions(float height_m, float wrist_span_m) noexcept;

// Wrist-to-wrist span of the model in T-pose (shoulders plus both arms).
[[nodiscard]] float WristSpan(const BodyDimensions& body) noexcept;

// Standing leg length (femur head to ankle, straight).
[[nodiscard]] inline float LegLength(const BodyDimensions& body) noexcept {
  return body.thigh_m + body.shin_m;
}

}  // namespace proprio::ik
