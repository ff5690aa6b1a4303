// Pelvis position and hip angle from the neck and the posture. With the feet planted, a
// lowered neck is explained by two motions: a lean (pivot at the hips, legs straight, the
// neck moves forward of the feet) or a crouch (knees bend, the pelvis drops and shifts
// back over the heels). The neck's forward offset from the support centre says how much
// of each; the classifier's state nudges the mix.
#pragma once

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "proprio/ik/body_io.hpp"

namespace proprio::ik {

struct PelvisParams {
  float crouch_back_shift = 0.45f;  // pelvis moves back by this x its drop when crouching
  float classifier_weight = 0.35f;  // how far a confident posture state moves the mix
  float hip_tilt_share = 0.45f;     // share of the trunk tilt taken by the pelvis
  float max_trunk_tilt_rad = 1.3f;
};

struct PelvisInput {
  glm::vec3 neck_m{0.0f};            // world
  glm::vec3 support_centre_m{0.0f};  // feet midpoint on the floor
  float heading_rad = 0.0f;
  float standing_pelvis_height_m = 1.0f;
  float trunk_length_m = 0.5f;       // pelvis -> neck, standing
  Posture posture = Posture::stand;
  float posture_confidence = 0.0f;
};

struct PelvisOutput {
  glm::vec3 pelvis_m{0.0f};
  glm::quat orientation{1.0f, 0.0f, 0.0f, 0.0f};  // heading plus the hip tilt
  float lean_share = 0.0f;  // 0 = all crouch, 1 = all lean (of the neck's drop)
  float drop_m = 0.0f;      // standing pelvis height - pelvis height
  float trunk_tilt_rad = 0.0f;
};

[[nodiscard]] PelvisOutput PlacePelvis(const PelvisParams& params, const PelvisInput& in) noexcept;

}  // namespace proprio::ik
