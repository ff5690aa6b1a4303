// Recentering: a yaw about +Y plus a floor translation applied to every tracked pose before
// the solver, so the direction the headset faced at `proprio recenter` becomes forward (-Z)
// and the head's floor position the origin. Solver thread only; identity until first set.
#pragma once

#include <glm/vec3.hpp>

#include "proprio/core/pose.hpp"
#include "proprio/daemon/device_state.hpp"

namespace proprio::daemon {

class Recenter {
 public:
  // Computes the transform from the headset's raw (not yet recentered) world pose.
  void set_from_head(const Pose& T_world_head) noexcept;
  void clear() noexcept { active_ = false; }
  [[nodiscard]] bool active() const noexcept { return active_; }
  [[nodiscard]] float yaw_rad() const noexcept { return yaw_rad_; }  // heading that became forward
  [[nodiscard]] const glm::vec3& origin_m() const noexcept { return origin_m_; }  // old floor point

  // T_recentered_world applied to a device's pose and world-frame velocities.
  void apply(DeviceState& state) const noexcept;
  [[nodiscard]] Pose apply(const Pose& T_world_x) const noexcept;

 private:
  bool active_ = false;
  float yaw_rad_ = 0.0f;
  glm::vec3 origin_m_{0.0f};
  Pose T_new_world_{};
};

}  // namespace proprio::daemon
