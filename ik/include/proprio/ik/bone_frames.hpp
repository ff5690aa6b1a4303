// Small helpers shared by the solvers: heading frames and bone orientations.
#pragma once

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

namespace proprio::ik {

// Yaw (radians, about +Y, 0 = facing -Z) of an orientation's forward (-Z) axis; stays
// defined when looking straight up or down (the up axis then supplies the heading).
[[nodiscard]] float HeadingOf(const glm::quat& q) noexcept;

// Rotation about +Y by yaw_rad.
[[nodiscard]] glm::quat HeadingRotation(float yaw_rad) noexcept;

// World orientation of a bone whose rest direction (in the heading frame `q_heading`) is
// `rest_dir` and whose current world direction is `dir`: the shortest arc from the rest
// direction, applied on top of the heading. A zero `dir` keeps the heading.
[[nodiscard]] glm::quat BoneOrientation(const glm::quat& q_heading, const glm::vec3& rest_dir,
                                        const glm::vec3& dir) noexcept;
// The same with the rest direction already turned into the world (q_heading * rest_dir), for
// callers that orient many bones against a few shared rest directions (WriteJointPoses).
[[nodiscard]] glm::quat BoneOrientationFromWorldRest(const glm::quat& q_heading, const glm::vec3& rest_world,
                                                     const glm::vec3& dir) noexcept;

// Normalised v, or `fallback` when v is (near) zero or not finite. Inline: the solver calls
// it ~150 times a frame, most of them in FABRIK's inner loop.
[[nodiscard]] inline glm::vec3 SafeNormalize(const glm::vec3& v, const glm::vec3& fallback) noexcept {
  const float len = glm::length(v);
  if (!(len > 1e-6f) || !std::isfinite(len)) return fallback;
  return v / len;
}

// Wraps an angle to (-pi, pi].
[[nodiscard]] float WrapPi(float a_rad) noexcept;

// 3s^2 - 2s^3 of s clamped to [0, 1]: a blend whose rate starts and ends at zero, so what it
// drives has no kink (no step in speed) where the blend starts or stops.
[[nodiscard]] inline float SmoothStep(float s) noexcept {
  const float c = s < 0.0f ? 0.0f : (s > 1.0f ? 1.0f : s);
  return c * c * (3.0f - 2.0f * c);
}

}  // namespace proprio::ik
