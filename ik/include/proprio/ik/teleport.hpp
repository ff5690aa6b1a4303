// Teleport locomotion (paper, "Перемещение в пространстве"): while the teleport button is
// held, a ballistic arc leaves the controller along its aim axis and is sampled until it
// meets the floor; the thumbstick picks the facing after the jump; releasing the button
// over a valid target moves the world offset so the user stands there.
//
// Frames: tracked poses are in play space (what fusion reports), Locomotion::world_offset
// is T_world_play; the arc, the floor (y = 0) and the target live in the world. Offsets
// are a yaw and a translation only, so the floor stays level.
#pragma once

#include "proprio/core/pose.hpp"
#include "proprio/ik/body_io.hpp"

namespace proprio::ik {

struct TeleportParams {
  float launch_speed_mps = 7.0f;  // arc speed along the aim axis (~5 m reach from 1.2 m, level)
  float gravity_mps2 = 9.81f;     // pulls the arc down along world -Y
  float max_flight_s = 2.0f;      // an arc that has not met the floor by then is no target
  float stick_dead_zone = 0.5f;   // smaller deflection keeps the current facing
};

// Yaw about +Y in radians: 0 faces -Z, positive turns left (right-handed).
[[nodiscard]] float YawOf(const glm::quat& q) noexcept;
[[nodiscard]] glm::quat YawRotation(float yaw_rad) noexcept;
// Facing after the jump: the stick direction relative to the horizontal aim direction
// (stick forward = face where you aimed, right = 90 deg to its right). Inside the dead zone
// the current head yaw is kept.
[[nodiscard]] float FacingYaw_rad(glm::vec2 thumbstick, float aim_yaw_rad, float head_yaw_rad,
                                  float dead_zone) noexcept;
// First t > 0 at which y0 + vy*t - g*t^2/2 = 0, or a negative value if there is none
// (start below the floor, g <= 0 and not falling).
[[nodiscard]] float FloorHitTime_s(float y0_m, float vy_mps, float g_mps2) noexcept;

// One frame of teleport; job style: fill the inputs, Validate(), Run().
struct TeleportJob {
  // Inputs.
  TeleportParams params{};
  Pose T_play_aim{};           // aim pose of the teleporting controller; the arc leaves along -Z
  bool aim_valid = false;
  Pose T_play_head{};          // for the confirm: the head's floor point lands on the target
  ControllerInput controller{};  // teleport_pressed = aiming; its release confirms
  // In/out: last frame's arc_active/target_valid/target detect the release; the offset
  // accumulates; `teleported` is true only in the frame whose Run() moved the offset (Run()
  // owns it: it clears it first, every frame). Caller-owned, persists across frames
  // (BodyOutput::locomotion).
  Locomotion* locomotion = nullptr;

  [[nodiscard]] bool Validate() const noexcept;
  // Returns false when the job does not validate; then *locomotion is unchanged but for
  // `teleported`, cleared (no jump this frame).
  bool Run() const noexcept;
};

}  // namespace proprio::ik
