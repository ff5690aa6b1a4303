// Internal: a scripted person is a Stance per instant (a few body-level parameters),
// turned into device poses by one shared function. Scenarios only write Stance curves.
#pragma once

#include <glm/vec3.hpp>
#include <glm/gtc/quaternion.hpp>

#include "proprio/drivers/fake/body_dims.hpp"
#include "proprio/drivers/fake/motion_source.hpp"

namespace proprio::drivers::fake::detail {

// A hand in the body frame (origin on the floor below the pelvis, facing -Z, upright).
struct HandTarget {
  glm::vec3 position_m{0.0f};
  glm::quat orientation{1.0f, 0.0f, 0.0f, 0.0f};
};

struct Stance {
  float crouch_m = 0.0f;           // how far hips, trunk and head drop (knees bend)
  float lean_rad = 0.0f;           // forward trunk pitch about the hips
  float yaw_rad = 0.0f;            // body heading, + = turned left (about +Y)
  glm::vec3 travel_m{0.0f};        // pelvis floor position (y ignored)
  glm::vec3 head_offset_m{0.0f};   // small head motion relative to the trunk
  float head_pitch_rad = 0.0f;     // nod (+ = look up)
  float head_yaw_rad = 0.0f;       // look left (+) / right relative to the trunk
  HandTarget left;
  HandTarget right;
  Posture posture = Posture::stand;
};

// Key hand targets, mirrored for the left hand (x < 0).
[[nodiscard]] HandTarget hand_tpose(const BodyDims& d, bool left) noexcept;
[[nodiscard]] HandTarget hand_rest(const BodyDims& d, bool left) noexcept;   // elbows bent, controllers forward
[[nodiscard]] HandTarget hand_reach(const BodyDims& d, bool left) noexcept;  // arm straight forward
[[nodiscard]] HandTarget hand_wave(const BodyDims& d, float phase_rad) noexcept;  // right hand beside head
[[nodiscard]] HandTarget blend(const HandTarget& a, const HandTarget& b, float w) noexcept;

// 6t^5 - 15t^4 + 10t^3 on [0, 1] (clamped): zero first and second derivative at both ends.
[[nodiscard]] float smoother(float t) noexcept;
// 0 -> 1 over [t0, t0+ramp], hold, 1 -> 0 over [t1-ramp, t1]; 0 outside.
[[nodiscard]] float envelope(float t, float t0, float t1, float ramp) noexcept;

[[nodiscard]] BodyTruth truth_from_stance(const BodyDims& d, const Stance& s) noexcept;

}  // namespace proprio::drivers::fake::detail
