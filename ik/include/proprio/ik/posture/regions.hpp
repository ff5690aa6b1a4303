// The paper's crouch / lean / step regions (side section: x forward along the pelvis,
// z up, standing head at (0, h), pelvis at h/2), in the two readings docs/posture.md
// compares. Pure, total functions: any finite input gives a region, h <= 0 gives stand.
//
// Source: the seed paper, section "Приседание VR-аватара": crouch region bounded by the
// parabola z = -x^2 + x + h, maximum-bend circle x^2 + (z - h)^2 = (h/2)^2, a step once
// the head leaves the circle.
#pragma once

#include "proprio/ik/body_io.hpp"

namespace proprio::ik::posture {

// Neither reading of the paper names a "stand" state: the head within this distance of
// the standing head point (fraction of h) is stand, in both readings, so that the two are
// compared on their region formulas only.
inline constexpr float kStandRadiusFrac = 0.06f;

struct RegionResult {
  Posture state = Posture::stand;
  // Distance to the nearest boundary of the chosen region, in metres (>= 0). Confidence is
  // derived from it, so points on a boundary are reported as uncertain.
  float margin_m = 0.0f;
};

// --- Reading 1: exactly as printed (x, z, h in metres; the formulas mix m and m^2). ---
[[nodiscard]] float ExactParabolaZ_m(float x_m, float h_m) noexcept;  // z = -x^2 + x + h
// x^2 + (z - h)^2 - (h/2)^2: < 0 inside the printed circle (centred on the standing head).
[[nodiscard]] float ExactCircleValue_m2(float x_m, float z_m, float h_m) noexcept;
[[nodiscard]] RegionResult ClassifyPaperExact(float x_m, float z_m, float h_m) noexcept;

// --- Reading 2: dimensionally consistent (docs/posture.md argues each change). ---
// u = d/h, v = z/h with d = the horizontal distance of the head from the support centre
// (forward and sideways alike). Parabola v = 1 - u - u^2, i.e. the printed one in units of
// h with the linear term falling away from the body on every side; circle about the pelvis
// (0, h/2) with radius h/2, the trunk length when the pelvis is at h/2.
[[nodiscard]] float SensibleParabolaZ_m(float d_m, float h_m) noexcept;
// Head distance from the pelvis minus the trunk length: > 0 outside the max-bend circle.
[[nodiscard]] float SensibleCircleGap_m(float d_m, float z_m, float h_m) noexcept;
[[nodiscard]] RegionResult ClassifyPaperSensible(float d_m, float z_m, float h_m) noexcept;

}  // namespace proprio::ik::posture
