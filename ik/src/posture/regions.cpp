// Region geometry of the paper's crouch/lean/step classifier, both readings.
#include "proprio/ik/posture/regions.hpp"

#include <algorithm>
#include <cmath>

namespace proprio::ik::posture {
namespace {

// Shared by both readings: stand is a small ball around the standing head point.
bool InStandZone(float x_m, float z_m, float h_m, float& margin_m) noexcept {
  const float r_m = kStandRadiusFrac * h_m;
  const float dist_m = std::hypot(x_m, z_m - h_m);
  margin_m = std::abs(r_m - dist_m);
  return dist_m < r_m;
}

RegionResult Degenerate() noexcept { return RegionResult{Posture::stand, 0.0f}; }

bool Usable(float a, float b, float h_m) noexcept {
  return std::isfinite(a) && std::isfinite(b) && std::isfinite(h_m) && h_m > 0.0f;
}

}  // namespace

float ExactParabolaZ_m(float x_m, float h_m) noexcept { return -x_m * x_m + x_m + h_m; }

float ExactCircleValue_m2(float x_m, float z_m, float h_m) noexcept {
  const float dz = z_m - h_m;
  const float r = 0.5f * h_m;
  return x_m * x_m + dz * dz - r * r;
}

RegionResult ClassifyPaperExact(float x_m, float z_m, float h_m) noexcept {
  if (!Usable(x_m, z_m, h_m)) return Degenerate();
  float stand_margin_m = 0.0f;
  if (InStandZone(x_m, z_m, h_m, stand_margin_m)) return {Posture::stand, stand_margin_m};
  // Geometric distance to the printed circle (centre (0, h), radius h/2).
  const float circle_margin_m = std::abs(std::hypot(x_m, z_m - h_m) - 0.5f * h_m);
  if (ExactCircleValue_m2(x_m, z_m, h_m) > 0.0f) {
    return {Posture::step, std::min(circle_margin_m, stand_margin_m)};
  }
  const float below_m = ExactParabolaZ_m(x_m, h_m) - z_m;  // vertical gap to the parabola
  const Posture s = below_m > 0.0f ? Posture::crouch : Posture::lean;
  return {s, std::min({std::abs(below_m), circle_margin_m, stand_margin_m})};
}

float SensibleParabolaZ_m(float d_m, float h_m) noexcept {
  if (!(h_m > 0.0f)) return 0.0f;
  const float u = std::abs(d_m) / h_m;
  return h_m * (1.0f - u - u * u);
}

float SensibleCircleGap_m(float d_m, float z_m, float h_m) noexcept {
  const float pelvis_m = 0.5f * h_m;
  return std::hypot(d_m, z_m - pelvis_m) - pelvis_m;
}

RegionResult ClassifyPaperSensible(float d_m, float z_m, float h_m) noexcept {
  if (!Usable(d_m, z_m, h_m)) return Degenerate();
  d_m = std::abs(d_m);
  float stand_margin_m = 0.0f;
  if (InStandZone(d_m, z_m, h_m, stand_margin_m)) return {Posture::stand, stand_margin_m};
  const float gap_m = SensibleCircleGap_m(d_m, z_m, h_m);
  if (gap_m > 0.0f) return {Posture::step, std::min(gap_m, stand_margin_m)};
  const float below_m = SensibleParabolaZ_m(d_m, h_m) - z_m;
  const Posture s = below_m > 0.0f ? Posture::crouch : Posture::lean;
  return {s, std::min({std::abs(below_m), -gap_m, stand_margin_m})};
}

}  // namespace proprio::ik::posture
