// One arm: clavicle, shoulder, elbow, wrist. Two-bone IK whose pole (elbow direction)
// blends the forearm direction read from the hand's orientation with a torso-relative
// default (down, out, back); the clavicle rotates towards far reaches; the forearm takes
// half of the hand's roll about it (from a rest reference mirrored per side). Keeps the last
// bend plane so the elbow never flips, and the last roll so the forearm never flips.
#pragma once

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "proprio/ik/skeleton.hpp"

namespace proprio::ik {

struct ArmParams {
  float hand_pole_weight = 0.8f;   // trust in the hand's forearm direction
  // The forearm's elbow hint says nothing about the bend plane when it lies on the
  // shoulder-wrist line (a straight arm): its direction off the line can turn half-way round
  // in one frame (respond_normal: the elbow moved 2.5 cm). Below this share of the forearm's
  // length off the line, the hand's pole turns from last frame's towards the hint's by only
  // that share of the angle between them: held near the line, never guessed, and a hint that
  // stays put is met exactly.
  float hand_pole_full_share = 0.5f;
  float elbow_back_share = 0.2f;   // the hand's elbow hint moves back by this x forearm (torso frame)
  float reach_start = 0.85f;       // clavicle starts to follow beyond this share of reach
  float max_clavicle_rad = 0.35f;  // at full reach
  float min_elbow_flex_rad = 0.0f;
  float max_elbow_flex_rad = 2.6f;  // ~150 deg
  // Share of the hand's roll about the forearm (pronation / supination) the forearm bone takes;
  // the hand takes all of it (its orientation is the controller's), the upper arm none (the
  // radius turns about the ulna below the elbow). 0.5 splits it evenly between the forearm's
  // elbow and wrist ends, the default of Unity's HumanDescription.lowerArmTwist.
  float forearm_twist_share = 0.5f;
  float max_hand_roll_rad = 4.71f;  // unwrapped roll beyond +-270 deg wraps (no endless winding)
  float soft_reach_share = 0.05f;  // of the arm's reach: soft IK (two_bone_ik.hpp), no elbow pop
};

struct ArmInput {
  int side = 0;                    // 0 = left (-x), 1 = right (+x)
  glm::vec3 upper_chest_m{0.0f};
  glm::quat torso{1.0f, 0.0f, 0.0f, 0.0f};  // world orientation of the chest frame
  glm::vec3 wrist_target_m{0.0f};
  glm::vec3 forearm_dir{0.0f, 1.0f, 0.0f};  // wrist -> elbow per the hand (world, unit)
  glm::quat hand_orientation{1.0f, 0.0f, 0.0f, 0.0f};
  bool hand_valid = true;          // false: arm hangs, pole from the torso only
  const BodyDimensions* body = nullptr;
};

struct ArmOutput {
  glm::vec3 clavicle_m{0.0f};  // the VRM shoulder bone
  glm::vec3 shoulder_m{0.0f};  // upper-arm root
  glm::vec3 elbow_m{0.0f};
  glm::vec3 wrist_m{0.0f};
  // The forearm bone's share of the hand's roll about the forearm (elbow -> wrist,
  // right-handed, world) from the rest reference. 0 without a tracked hand. The hand bone
  // itself takes the controller's orientation, roll included, so its twist is not output.
  float forearm_twist_rad = 0.0f;
  bool reached = false;
};

class ArmSolver {
 public:
  explicit ArmSolver(const ArmParams& params = {}) noexcept : p_(params) {}
  [[nodiscard]] bool Validate(const ArmInput& in) const noexcept;
  bool Run(const ArmInput& in, ArmOutput& out) noexcept;
  void Reset() noexcept {
    has_normal_ = false;
    has_twist_ = false;
    has_hand_pole_ = false;
  }

 private:
  ArmParams p_;
  glm::vec3 last_normal_{0.0f};
  bool has_normal_ = false;
  glm::vec3 last_hand_pole_{0.0f};  // the hand's pole direction last frame (hand_pole_full_share)
  bool has_hand_pole_ = false;
  float last_twist_rad_ = 0.0f;  // last frame's unwrapped hand roll
  bool has_twist_ = false;
};

}  // namespace proprio::ik
