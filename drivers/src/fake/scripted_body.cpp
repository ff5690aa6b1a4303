#include "scripted_body.hpp"

#include <algorithm>
#include <cmath>

namespace proprio::drivers::fake::detail {

namespace {
glm::vec3 mirror(glm::vec3 p, bool left) { return left ? glm::vec3{-p.x, p.y, p.z} : p; }
}  // namespace

HandTarget hand_tpose(const BodyDims& d, bool left) noexcept {
  return {mirror({d.tpose_hand_x_m(), d.shoulder_height_m, 0.0f}, left), {1.0f, 0.0f, 0.0f, 0.0f}};
}

HandTarget hand_rest(const BodyDims& d, bool left) noexcept {
  const float s = d.height_m / 1.75f;
  return {mirror({0.5f * d.shoulder_width_m - 0.02f * s, 0.60f * d.height_m, -0.28f * s}, left),
          {1.0f, 0.0f, 0.0f, 0.0f}};
}

HandTarget hand_reach(const BodyDims& d, bool left) noexcept {
  return {mirror({0.5f * d.shoulder_width_m, d.shoulder_height_m, -d.arm_reach_m()}, left),
          {1.0f, 0.0f, 0.0f, 0.0f}};
}

HandTarget hand_wave(const BodyDims& d, float phase_rad) noexcept {
  const float s = d.height_m / 1.75f;
  const float swing = std::sin(phase_rad);
  HandTarget h;
  h.position_m = {0.5f * d.shoulder_width_m + (0.15f + 0.10f * swing) * s, d.eye_height_m + 0.10f * s,
                  -0.08f * s};
  // Controller points up while waving; the wrist rolls with the swing.
  h.orientation = glm::angleAxis(-0.5f * swing, glm::vec3{0.0f, 0.0f, 1.0f}) *
                  glm::angleAxis(1.4f, glm::vec3{1.0f, 0.0f, 0.0f});
  return h;
}

HandTarget blend(const HandTarget& a, const HandTarget& b, float w) noexcept {
  return {a.position_m + (b.position_m - a.position_m) * w, glm::slerp(a.orientation, b.orientation, w)};
}

float smoother(float t) noexcept {
  const float x = std::clamp(t, 0.0f, 1.0f);
  return x * x * x * (x * (x * 6.0f - 15.0f) + 10.0f);
}

float envelope(float t, float t0, float t1, float ramp) noexcept {
  if (t <= t0 || t >= t1) return 0.0f;
  return std::min(smoother((t - t0) / ramp), smoother((t1 - t) / ramp));
}

BodyTruth truth_from_stance(const BodyDims& d, const Stance& s) noexcept {
  // Upper body: lean about the hips, then the whole body drops, turns and travels.
  const glm::vec3 pivot{0.0f, d.hip_height_m, 0.0f};
  const glm::quat lean = glm::angleAxis(-s.lean_rad, kRight);  // head goes towards -Z
  const glm::quat yaw = glm::angleAxis(s.yaw_rad, kUp);
  const glm::vec3 base{s.travel_m.x, -s.crouch_m, s.travel_m.z};
  auto place = [&](const glm::vec3& p_body) { return base + yaw * (pivot + lean * (p_body - pivot)); };

  BodyTruth t;
  const glm::vec3 eye{0.0f, d.eye_height_m, -d.eye_forward_m};
  t.T_world_head.position_m = place(eye + s.head_offset_m);
  t.T_world_head.orientation = yaw * lean * glm::angleAxis(s.head_yaw_rad, kUp) *
                               glm::angleAxis(s.head_pitch_rad, kRight);
  t.T_world_left = {place(s.left.position_m), yaw * lean * s.left.orientation};
  t.T_world_right = {place(s.right.position_m), yaw * lean * s.right.orientation};
  t.source_frame = -1;
  t.posture = s.posture;
  return t;
}

}  // namespace proprio::drivers::fake::detail
