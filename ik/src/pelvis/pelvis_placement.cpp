#include "proprio/ik/pelvis_placement.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "proprio/ik/bone_frames.hpp"

namespace proprio::ik {
namespace {
glm::vec3 Flat(const glm::vec3& v) noexcept { return {v.x, 0.0f, v.z}; }

// Pelvis at horizontal position `xz` whose distance to the neck is the trunk length.
glm::vec3 BelowNeck(const glm::vec3& neck, const glm::vec3& xz, float trunk) noexcept {
  const float h2 = glm::dot(Flat(neck - xz), Flat(neck - xz));
  const float dy = std::sqrt(std::max(trunk * trunk - h2, 0.0f));
  return {xz.x, neck.y - dy, xz.z};
}
}  // namespace

PelvisOutput PlacePelvis(const PelvisParams& p, const PelvisInput& in) noexcept {
  PelvisOutput out;
  const float L = std::max(in.trunk_length_m, 0.05f);
  const float P0 = in.standing_pelvis_height_m;
  const glm::vec3 fwd{-std::sin(in.heading_rad), 0.0f, -std::cos(in.heading_rad)};
  const float drop = std::clamp(P0 + L - in.neck_m.y, 0.0f, L);  // how far the neck came down
  // Neck offset from the feet, along the heading (lean moves it forward).
  const glm::vec3 off = Flat(in.neck_m - in.support_centre_m);
  const float ahead = std::max(glm::dot(off, fwd), 0.0f);
  // A pure hip pivot with straight legs would put the neck this far ahead for this drop.
  const float lean_ahead = std::sqrt(std::max(L * L - (L - drop) * (L - drop), 0.0f));
  float share = lean_ahead > 0.02f ? std::clamp(ahead / lean_ahead, 0.0f, 1.0f) : 0.0f;
  const float c = std::clamp(in.posture_confidence, 0.0f, 1.0f) * p.classifier_weight;
  if (in.posture == Posture::lean) share += (1.0f - share) * c;
  if (in.posture == Posture::crouch) share -= share * c;

  // Lean: the pelvis stays at standing height, the trunk pivots forward over it.
  const glm::vec3 lean_xz = Flat(in.neck_m) - fwd * lean_ahead;
  glm::vec3 lean_pelvis{lean_xz.x, std::min(P0, in.neck_m.y), lean_xz.z};
  if (drop < 1e-4f) lean_pelvis = BelowNeck(in.neck_m, Flat(in.neck_m), L);

  // Crouch: the pelvis drops and moves back over the heels; iterate the coupling.
  glm::vec3 crouch = BelowNeck(in.neck_m, Flat(in.neck_m), L);
  for (int it = 0; it < 4; ++it) {
    const float d = std::max(P0 - crouch.y, 0.0f);
    glm::vec3 xz = Flat(in.neck_m) - fwd * (p.crouch_back_shift * d);
    const glm::vec3 h = Flat(in.neck_m) - xz;
    const float hl = glm::length(h);
    const float max_h = L * std::sin(p.max_trunk_tilt_rad);
    if (hl > max_h) xz = Flat(in.neck_m) - h * (max_h / hl);
    crouch = BelowNeck(in.neck_m, xz, L);
  }

  out.pelvis_m = lean_pelvis * share + crouch * (1.0f - share);
  out.lean_share = share;
  out.drop_m = P0 - out.pelvis_m.y;
  const glm::vec3 trunk = in.neck_m - out.pelvis_m;
  out.trunk_tilt_rad = std::acos(std::clamp(trunk.y / std::max(glm::length(trunk), 1e-4f), -1.0f, 1.0f));
  // Hip angle: the pelvis takes a share of the trunk's tilt (about the heading's right axis).
  const glm::quat yaw = YawRotation(in.heading_rad);
  const glm::vec3 trunk_dir = SafeNormalize(trunk, glm::vec3(0.0f, 1.0f, 0.0f));
  const glm::vec3 tilted = SafeNormalize(glm::mix(glm::vec3(0.0f, 1.0f, 0.0f), trunk_dir, p.hip_tilt_share),
                                         glm::vec3(0.0f, 1.0f, 0.0f));
  out.orientation = BoneOrientation(yaw, glm::vec3(0.0f, 1.0f, 0.0f), tilted);
  return out;
}

}  // namespace proprio::ik
