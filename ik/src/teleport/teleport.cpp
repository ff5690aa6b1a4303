// Teleport arc, facing and confirm (teleport.hpp).
#include "proprio/ik/teleport.hpp"

#include <algorithm>
#include <cmath>

namespace proprio::ik {
namespace {

bool Finite(const glm::vec3& v) noexcept {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool UsablePose(const Pose& p) noexcept {
  const glm::quat& q = p.orientation;
  const float n = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
  return Finite(p.position_m) && std::isfinite(n) && n > 0.25f;
}

}  // namespace

float YawOf(const glm::quat& q) noexcept {
  const glm::vec3 f = q * glm::vec3(0.0f, 0.0f, -1.0f);
  if (std::abs(f.x) + std::abs(f.z) < 1e-6f) {
    // Looking straight up or down: the up axis of the device tells the heading instead.
    const glm::vec3 u = q * glm::vec3(0.0f, 1.0f, 0.0f);
    return std::atan2(u.x * f.y, u.z * f.y);
  }
  return std::atan2(-f.x, -f.z);
}

glm::quat YawRotation(float yaw_rad) noexcept {
  return glm::angleAxis(yaw_rad, glm::vec3(0.0f, 1.0f, 0.0f));
}

float FacingYaw_rad(glm::vec2 stick, float aim_yaw_rad, float head_yaw_rad,
                    float dead_zone) noexcept {
  if (!std::isfinite(stick.x) || !std::isfinite(stick.y)) return head_yaw_rad;
  if (std::hypot(stick.x, stick.y) < dead_zone) return head_yaw_rad;
  // Stick +y is forward, +x right; turning right is a negative yaw.
  return aim_yaw_rad + std::atan2(-stick.x, stick.y);
}

float FloorHitTime_s(float y0_m, float vy_mps, float g_mps2) noexcept {
  if (y0_m < 0.0f) return -1.0f;
  if (g_mps2 <= 0.0f) return vy_mps < 0.0f ? -y0_m / vy_mps : -1.0f;
  // Larger root of g/2 t^2 - vy t - y0 = 0; the discriminant is >= vy^2 since y0 >= 0.
  const float disc = vy_mps * vy_mps + 2.0f * g_mps2 * y0_m;
  return (vy_mps + std::sqrt(disc)) / g_mps2;
}

bool TeleportJob::Validate() const noexcept {
  const TeleportParams& p = params;
  const bool params_ok = std::isfinite(p.launch_speed_mps) && p.launch_speed_mps > 0.0f &&
                         std::isfinite(p.gravity_mps2) && p.gravity_mps2 > 0.0f &&
                         std::isfinite(p.max_flight_s) && p.max_flight_s > 0.0f &&
                         std::isfinite(p.stick_dead_zone);
  return params_ok && locomotion != nullptr && UsablePose(T_play_aim) &&
         UsablePose(T_play_head) && UsablePose(locomotion->world_offset);
}

bool TeleportJob::Run() const noexcept {
  // The one place the flag is cleared: every frame starts with no jump, also one that
  // cannot run (no aim pose), so it is set in exactly the confirm frame.
  if (locomotion != nullptr) locomotion->teleported = false;
  if (!Validate()) return false;
  Locomotion& loco = *locomotion;
  const Pose& T_world_play = loco.world_offset;
  const bool aiming = controller.teleport_pressed && aim_valid;

  if (!aiming) {
    // Release over a valid target: move the play space so the head's floor point lands on
    // the target and the head faces the chosen yaw.
    if (loco.arc_active && loco.target_valid && !controller.teleport_pressed) {
      const glm::vec3 head_floor_play{T_play_head.position_m.x, 0.0f, T_play_head.position_m.z};
      const float turn_rad = YawOf(loco.target.orientation) - YawOf(T_play_head.orientation);
      const glm::quat q = YawRotation(turn_rad);
      loco.world_offset = Pose{loco.target.position_m - q * head_floor_play, q};
      loco.teleported = true;
    }
    loco.arc_active = false;
    loco.target_valid = false;
    loco.arc_point_count = 0;
    return true;
  }

  // Ballistic arc in the world: p(t) = p0 + v0 t - (g/2) t^2 ŷ.
  const Pose T_world_aim = T_world_play * T_play_aim;
  const glm::vec3 p0 = T_world_aim.position_m;
  const glm::vec3 dir =
      glm::normalize(T_world_aim.orientation * glm::vec3(0.0f, 0.0f, -1.0f));
  const glm::vec3 v0 = params.launch_speed_mps * dir;
  const float g = params.gravity_mps2;
  const float t_hit = FloorHitTime_s(p0.y, v0.y, g);
  const bool lands = t_hit >= 0.0f && t_hit <= params.max_flight_s;
  const float t_end = lands ? t_hit : params.max_flight_s;

  // Uniform in time, the last sample exactly at the end (the floor when it lands).
  const std::uint32_t n = static_cast<std::uint32_t>(kMaxArcPoints);
  for (std::uint32_t i = 0; i < n; ++i) {
    const float t = t_end * static_cast<float>(i) / static_cast<float>(n - 1);
    glm::vec3 p = p0 + v0 * t;
    p.y -= 0.5f * g * t * t;
    loco.arc_points_m[i] = p;
  }
  if (lands) loco.arc_points_m[n - 1].y = 0.0f;  // remove rounding at the contact point
  loco.arc_point_count = n;
  loco.arc_active = true;
  loco.target_valid = lands;
  if (lands) {
    const float aim_yaw = std::atan2(-dir.x, -dir.z);
    const float head_yaw = YawOf((T_world_play * T_play_head).orientation);
    const float facing = FacingYaw_rad(controller.thumbstick, aim_yaw, head_yaw,
                                       params.stick_dead_zone);
    loco.target = Pose{loco.arc_points_m[n - 1], YawRotation(facing)};
  }
  return true;
}

}  // namespace proprio::ik
