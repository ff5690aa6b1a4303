#include "proprio/daemon/recenter.hpp"

#include <cmath>

#include <glm/gtc/quaternion.hpp>

namespace proprio::daemon {

void Recenter::set_from_head(const Pose& T_world_head) noexcept {
  const glm::vec3 forward = T_world_head.orientation * glm::vec3(0.0f, 0.0f, -1.0f);
  // Heading psi with forward = (-sin psi, 0, -cos psi); looking straight up/down keeps the old one.
  if (std::hypot(forward.x, forward.z) > 1e-3f) yaw_rad_ = std::atan2(-forward.x, -forward.z);
  origin_m_ = {T_world_head.position_m.x, 0.0f, T_world_head.position_m.z};
  const glm::quat q_new_world = glm::angleAxis(-yaw_rad_, glm::vec3(0.0f, 1.0f, 0.0f));
  T_new_world_ = Pose{q_new_world * -origin_m_, q_new_world};
  active_ = true;
}

Pose Recenter::apply(const Pose& T_world_x) const noexcept {
  return active_ ? T_new_world_ * T_world_x : T_world_x;
}

void Recenter::apply(DeviceState& state) const noexcept {
  if (!active_) return;
  state.T_world_device = T_new_world_ * state.T_world_device;
  state.linear_velocity_mps = T_new_world_.orientation * state.linear_velocity_mps;
  state.angular_velocity_radps = T_new_world_.orientation * state.angular_velocity_radps;
}

}  // namespace proprio::daemon
