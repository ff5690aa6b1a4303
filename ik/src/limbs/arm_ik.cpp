#include "proprio/ik/arm_ik.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "proprio/ik/bone_frames.hpp"
#include "proprio/ik/two_bone_ik.hpp"

namespace proprio::ik {
namespace {
bool Finite(const glm::vec3& v) noexcept { return std::isfinite(v.x + v.y + v.z); }
glm::vec3 Perp(const glm::vec3& v, const glm::vec3& axis) noexcept { return v - axis * glm::dot(v, axis); }
}  // namespace

bool ArmSolver::Validate(const ArmInput& in) const noexcept {
  return in.body != nullptr && (in.side == 0 || in.side == 1) && Finite(in.upper_chest_m) &&
         Finite(in.wrist_target_m) && Finite(in.forearm_dir) &&
         std::isfinite(in.torso.w + in.torso.x + in.torso.y + in.torso.z);
}

bool ArmSolver::Run(const ArmInput& in, ArmOutput& out) noexcept {
  if (!Validate(in)) return false;
  const BodyDimensions& b = *in.body;
  const float s = in.side == 0 ? -1.0f : 1.0f;
  const glm::quat torso = glm::normalize(in.torso);
  const glm::vec3 up = torso * glm::vec3(0.0f, 1.0f, 0.0f);
  const glm::vec3 out_dir = torso * glm::vec3(s, 0.0f, 0.0f);
  const glm::vec3 back = torso * glm::vec3(0.0f, 0.0f, 1.0f);
  const float upper_h = b.neck_height_m - b.shoulder_drop_m - b.upper_chest_height_m;
  out.clavicle_m = in.upper_chest_m + out_dir * b.clavicle_half_width_m;
  glm::vec3 shoulder = in.upper_chest_m + out_dir * b.shoulder_half_width_m + up * upper_h + back * b.shoulder_back_m;
  const float reach = b.upper_arm_m + b.forearm_m;
  glm::vec3 target = in.hand_valid ? in.wrist_target_m : shoulder - up * reach;

  // Clavicle: beyond `reach_start`, swing the shoulder about the clavicle pivot towards the hand.
  // Only reaches up or forward move the clavicle: a hanging arm at full length must not
  // shrug the shoulder down (and flicker as the reach share crosses the threshold).
  const float share = glm::length(target - shoulder) / reach;
  const glm::vec3 reach_dir = SafeNormalize(target - shoulder, -up);
  const float up_or_forward = std::clamp(glm::dot(reach_dir, up) + glm::dot(reach_dir, -back), 0.0f, 1.0f);
  if (in.hand_valid && share > p_.reach_start && up_or_forward > 0.0f) {
    // Eased in (smoothstep), so the shoulder's speed does not step as the reach crosses reach_start.
    const float k = up_or_forward * SmoothStep((share - p_.reach_start) / (1.2f - p_.reach_start));
    const glm::vec3 arm = shoulder - out.clavicle_m;
    const glm::vec3 axis = glm::cross(arm, target - out.clavicle_m);
    if (glm::length(axis) > 1e-6f) {
      shoulder = out.clavicle_m + glm::angleAxis(k * p_.max_clavicle_rad, glm::normalize(axis)) * arm;
    }
  }
  out.shoulder_m = shoulder;

  // Pole: the hand's forearm says where the elbow is; the torso default keeps it down and out.
  const glm::vec3 axis = SafeNormalize(target - shoulder, -up);
  const glm::vec3 torso_pole = SafeNormalize(Perp(-up + 0.5f * out_dir + 0.3f * back, axis), -up);
  glm::vec3 pole = torso_pole;
  if (in.hand_valid) {
    // The hand's forearm, then a little further back: the mocap elbows sit 1-3 cm behind
    // where the forearm direction alone puts them, on both rig families.
    const glm::vec3 elbow_hint = target + (in.forearm_dir + p_.elbow_back_share * back) * b.forearm_m;
    const glm::vec3 hint_off_line = Perp(elbow_hint - shoulder, axis);
    glm::vec3 hand_pole = SafeNormalize(hint_off_line, torso_pole);
    if (has_hand_pole_ && p_.hand_pole_full_share > 0.0f) {
      const float m = std::clamp(glm::length(hint_off_line) / (p_.hand_pole_full_share * b.forearm_m), 0.0f, 1.0f);
      // Turn from last frame's pole towards the hint's about the limb axis (both are
      // perpendicular to it), by m of the angle between them: no sum of opposite poles
      // passing through zero.
      const glm::vec3 last_pole = SafeNormalize(Perp(last_hand_pole_, axis), hand_pole);
      const float angle = std::atan2(glm::dot(glm::cross(last_pole, hand_pole), axis), glm::dot(last_pole, hand_pole));
      hand_pole = glm::angleAxis(m * angle, axis) * last_pole;
    }
    last_hand_pole_ = hand_pole;
    has_hand_pole_ = true;
    pole = p_.hand_pole_weight * hand_pole + (1.0f - p_.hand_pole_weight) * torso_pole;
  } else {
    has_hand_pole_ = false;
  }
  TwoBoneInput ik;
  ik.root_m = shoulder;
  ik.target_m = target;
  ik.upper_m = b.upper_arm_m;
  ik.lower_m = b.forearm_m;
  ik.pole = pole;
  // Continuity: a vanishing pole falls back to the previous bend plane, never a guess.
  ik.fallback_pole = has_normal_ ? glm::cross(last_normal_, axis) : torso_pole;
  ik.min_flex_rad = p_.min_elbow_flex_rad;
  ik.max_flex_rad = p_.max_elbow_flex_rad;
  ik.soft_m = p_.soft_reach_share * reach;
  const TwoBoneOutput r = SolveTwoBone(ik);
  last_normal_ = r.bend_normal;
  has_normal_ = true;
  out.elbow_m = r.middle_m;
  out.wrist_m = r.end_m;
  out.reached = r.reached;

  // Forearm twist: the hand's roll about the forearm, from a rest reference mirrored per side:
  // the elbow's hinge axis turned outwards (-s x bend normal: for a relaxed arm, whose elbow
  // bends forward, the arm's outer side), against the hand's outward axis (s x its +x). Both
  // mirror with the side, so a relaxed arm has none on either side and mirrored poses twist by
  // opposite angles (the unmirrored normal gave a relaxed right forearm ~90 deg, the left ~0).
  // Unwrapped against the last frame, so a roll through +-180 deg does not flip the forearm.
  out.forearm_twist_rad = 0.0f;
  if (!in.hand_valid) {
    has_twist_ = false;  // the head's orientation stands in for the hand's: no roll to read
    return true;
  }
  const glm::vec3 fore = SafeNormalize(out.wrist_m - out.elbow_m, -up);
  const glm::vec3 hand_out = Perp(glm::normalize(in.hand_orientation) * glm::vec3(s, 0.0f, 0.0f), fore);
  const glm::vec3 rest_out = Perp(-s * r.bend_normal, fore);
  if (glm::length(hand_out) > 1e-3f && glm::length(rest_out) > 1e-3f) {
    const glm::vec3 a = glm::normalize(rest_out), c = glm::normalize(hand_out);
    float roll = std::atan2(glm::dot(glm::cross(a, c), fore), glm::dot(a, c));
    if (has_twist_) roll = last_twist_rad_ + WrapPi(roll - last_twist_rad_);
    if (std::fabs(roll) > p_.max_hand_roll_rad) roll = WrapPi(roll);  // no endless winding
    last_twist_rad_ = roll;
    has_twist_ = true;
  }
  // The hand's axis along the forearm (or a degenerate hinge): keep the last roll.
  if (has_twist_) out.forearm_twist_rad = p_.forearm_twist_share * last_twist_rad_;
  return true;
}

}  // namespace proprio::ik
