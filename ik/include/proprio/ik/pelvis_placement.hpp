// Pelvis position and hip angle from the neck, the planted feet and the posture. The hips
// stay over the support centre and, as they drop, move back away from the leaning upper
// body (for balance); the trunk keeps its length. When that would need longer legs, the
// trunk pivots at the hips instead (a lean); when even an upright trunk cannot reach, the
// body rises (a jump). A crouch/lean state from the classifier scales the back shift.
#pragma once

#include <optional>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "proprio/ik/body_io.hpp"

namespace proprio::ik {

struct PelvisParams {
  float crouch_back_shift = 0.40f;  // pelvis moves back by this x its drop
  // ... and by this x the neck's horizontal reach beyond the feet: a bow or a reach
  // forward pushes the hips back so the body's weight stays over the feet.
  float lean_back_shift = 0.25f;
  float classifier_weight = 0.35f;  // how far a confident posture state moves the mix
  float hip_tilt_share = 0.45f;     // share of the trunk tilt taken by the pelvis
  float max_trunk_tilt_rad = 1.3f;
};

struct PelvisInput {
  glm::vec3 neck_m{0.0f};            // world
  glm::vec3 support_centre_m{0.0f};  // where the standing pelvis sits over the feet (floor)
  // Where the feet are (floor): the upper body bends away from here and the hips go back
  // the other way. Unset: the support centre. The solver moves the support centre under the
  // neck as the trunk rights itself; the bend direction taken from that point swung round
  // to the heading the moment it reached the neck (a 7 mm step of the hips in one frame).
  std::optional<glm::vec3> feet_centre_m;
  float heading_rad = 0.0f;
  float standing_pelvis_height_m = 1.0f;
  float trunk_length_m = 0.5f;       // pelvis -> neck, standing
  Posture posture = Posture::stand;
  float posture_confidence = 0.0f;
};

struct PelvisOutput {
  glm::vec3 pelvis_m{0.0f};
  glm::quat orientation{1.0f, 0.0f, 0.0f, 0.0f};  // heading plus the hip tilt
  float lean_share = 0.0f;  // of the neck's drop explained by the hips (1) vs knees (0)
  float drop_m = 0.0f;      // standing pelvis height - pelvis height
  float trunk_tilt_rad = 0.0f;
};

[[nodiscard]] PelvisOutput PlacePelvis(const PelvisParams& params, const PelvisInput& in) noexcept;

}  // namespace proprio::ik
