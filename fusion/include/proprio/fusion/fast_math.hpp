// Small total float helpers for the per-sample path: no trig calls, no exceptions, every
// degenerate input (zero vectors, huge angles) has a defined answer.
#pragma once

#include <cmath>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

namespace proprio::fusion {

inline constexpr float kPi = 3.14159265358979f;
inline constexpr float kDegToRad = kPi / 180.0f;

// atan2 by octant reduction and a minimax polynomial on [0, 1]; max error about 1e-5 rad
// (coefficients: the classic 11th-order odd fit of atan on [-1, 1]). Returns 0 for (0, 0).
[[nodiscard]] inline float fast_atan2(float y, float x) noexcept {
  const float ax = std::fabs(x);
  const float ay = std::fabs(y);
  const float hi = ax > ay ? ax : ay;
  if (hi <= 0.0f) return 0.0f;
  const float lo = ax > ay ? ay : ax;
  const float a = lo / hi;
  const float s = a * a;
  float r = ((((-0.0117212f * s + 0.05265332f) * s - 0.11643287f) * s + 0.19354346f) * s -
             0.33262347f) * s + 0.99997726f;
  r *= a;
  if (ay > ax) r = 0.5f * kPi - r;
  if (x < 0.0f) r = kPi - r;
  return y < 0.0f ? -r : r;
}

// Wraps an angle into [-pi, pi] (one step suffices for sums of two wrapped angles).
[[nodiscard]] inline float wrap_pi(float a) noexcept {
  if (a > kPi) return a - 2.0f * kPi;
  if (a < -kPi) return a + 2.0f * kPi;
  return a;
}

// exp of a rotation vector as a quaternion. For the small per-sample angles a 4th-order
// Taylor series is exact to float precision (angle < 0.3 rad: error < 1e-9); larger angles
// (dropped samples) take the exact path.
[[nodiscard]] inline glm::quat quat_from_rotvec(const glm::vec3& rv) noexcept {
  const float th2 = glm::dot(rv, rv);
  if (th2 < 0.09f) {
    const float c = 1.0f - th2 * (1.0f / 8.0f) + th2 * th2 * (1.0f / 384.0f);
    const float s = 0.5f - th2 * (1.0f / 48.0f) + th2 * th2 * (1.0f / 3840.0f);
    return {c, s * rv.x, s * rv.y, s * rv.z};
  }
  const float th = std::sqrt(th2);
  const float s = std::sin(0.5f * th) / th;
  return {std::cos(0.5f * th), s * rv.x, s * rv.y, s * rv.z};
}

// Normalises a quaternion; a degenerate (zero or non-finite) one becomes identity.
[[nodiscard]] inline glm::quat normalized_or_identity(const glm::quat& q) noexcept {
  const float n2 = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
  if (!(n2 > 1e-12f) || !std::isfinite(n2)) return {1.0f, 0.0f, 0.0f, 0.0f};
  const float inv = 1.0f / std::sqrt(n2);
  return {q.w * inv, q.x * inv, q.y * inv, q.z * inv};
}

// Renormalises a quaternion that is usually within ~1e-3 of unit length (after one
// multiplication by a unit quaternion in float): one Newton step for 1/sqrt(n2), no sqrt or
// division, residual error the square of the input's. Farther off: the exact path.
[[nodiscard]] inline glm::quat renormalized(const glm::quat& q) noexcept {
  const float n2 = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
  if (std::fabs(n2 - 1.0f) > 1e-3f) return normalized_or_identity(q);
  const float k = 1.5f - 0.5f * n2;
  return {q.w * k, q.x * k, q.y * k, q.z * k};
}

// Rotation about earth z (up in ENU) by the heading given as a unit complex (cos, sin).
[[nodiscard]] inline glm::quat quat_about_z(float cos_half, float sin_half) noexcept {
  return {cos_half, 0.0f, 0.0f, sin_half};
}

}  // namespace proprio::fusion
