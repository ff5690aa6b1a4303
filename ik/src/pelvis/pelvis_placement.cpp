#include "proprio/ik/pelvis_placement.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "proprio/ik/bone_frames.hpp"

namespace proprio::ik {
namespace {
glm::vec3 Flat(const glm::vec3& v) noexcept { return {v.x, 0.0f, v.z}; }

}  // namespace

PelvisOutput PlacePelvis(const PelvisParams& p, const PelvisInput& in) noexcept {
  PelvisOutput out;
  const float L = std::max(in.trunk_length_m, 0.05f);
  const float P0 = in.standing_pelvis_height_m;
  const glm::vec3 fwd{-std::sin(in.heading_rad), 0.0f, -std::cos(in.heading_rad)};
  const glm::vec3 neck_xz = Flat(in.neck_m);
  const glm::vec3 support = Flat(in.support_centre_m);
  // The upper body leans towards the neck; the hips go the other way for balance.
  // 5 mm of the heading keeps the direction defined with the neck right over the feet.
  const glm::vec3 dir = in.feet_centre_m ? SafeNormalize(neck_xz - Flat(*in.feet_centre_m) + fwd * 0.005f, fwd)
                                         : SafeNormalize(neck_xz - support, fwd);
  float back = p.crouch_back_shift;
  const float c = std::clamp(in.posture_confidence, 0.0f, 1.0f) * p.classifier_weight;
  if (in.posture == Posture::crouch) back *= 1.0f + c;
  if (in.posture == Posture::lean) back *= 1.0f - c;
  const float max_h = L * std::sin(p.max_trunk_tilt_rad);
  const float reach_m = glm::length(neck_xz - support);
  glm::vec3 pelvis{support.x, P0, support.z};
  float share = 1.0f;  // of the neck's drop explained by bending at the hips
  for (int it = 0; it < 4; ++it) {
    const float drop = std::max(P0 - pelvis.y, 0.0f);
    glm::vec3 xz = support - dir * (back * drop + p.lean_back_shift * reach_m);
    glm::vec3 h = neck_xz - xz;
    float hl = glm::length(h);
    if (hl > max_h) {
      xz = neck_xz - h * (max_h / hl);
      hl = max_h;
    }
    float y = in.neck_m.y - std::sqrt(std::max(L * L - hl * hl, 0.0f));
    if (y > P0) {
      // Legs cannot get longer: the trunk pivots at the hips instead (a lean), or the
      // whole body rises off the floor when even an upright trunk is too short (a jump).
      y = std::max(P0, in.neck_m.y - L);
      const float hp = std::sqrt(std::max(L * L - (in.neck_m.y - y) * (in.neck_m.y - y), 0.0f));
      xz = neck_xz - SafeNormalize(h, dir) * hp;
    }
    pelvis = {xz.x, y, xz.z};
  }
  const float neck_drop = std::max(P0 + L - in.neck_m.y, 0.0f);
  if (neck_drop > 1e-3f) share = std::clamp(1.0f - (P0 - pelvis.y) / neck_drop, 0.0f, 1.0f);
  out.pelvis_m = pelvis;
  out.lean_share = share;
  out.drop_m = P0 - out.pelvis_m.y;
  const glm::vec3 trunk = in.neck_m - out.pelvis_m;
  out.trunk_tilt_rad = std::acos(std::clamp(trunk.y / std::max(glm::length(trunk), 1e-4f), -1.0f, 1.0f));
  // Hip angle: the pelvis takes a share of the trunk's tilt (about the heading's right axis).
  const glm::quat yaw = HeadingRotation(in.heading_rad);
  const glm::vec3 trunk_dir = SafeNormalize(trunk, glm::vec3(0.0f, 1.0f, 0.0f));
  const glm::vec3 tilted = SafeNormalize(glm::mix(glm::vec3(0.0f, 1.0f, 0.0f), trunk_dir, p.hip_tilt_share),
                                         glm::vec3(0.0f, 1.0f, 0.0f));
  out.orientation = BoneOrientation(yaw, glm::vec3(0.0f, 1.0f, 0.0f), tilted);
  return out;
}

}  // namespace proprio::ik
