// The naive reference solver: pelvis straight below the head, torso upright, arms and legs
// hanging. The daemon's walking skeleton uses it, and bench/ measures BodySolver against it.
#pragma once

#include "proprio/ik/body_io.hpp"
#include "proprio/ik/skeleton.hpp"

namespace proprio::ik {

struct NaivePlacementJob {
  // Inputs.
  const BodyInput* input = nullptr;
  const BodyDimensions* body = nullptr;
  glm::vec3 head_joint_in_headset_m{0.0f};  // skull-base joint in the headset frame
  // Output: all 22 joints (world), flags, posture (always stand, confidence 0).
  BodyOutput* output = nullptr;

  // False when a pointer is missing or the head pose is invalid / not finite.
  [[nodiscard]] bool Validate() const noexcept;
  // Returns false (output untouched) when Validate() fails. No allocation.
  bool Run() const noexcept;
};

}  // namespace proprio::ik
