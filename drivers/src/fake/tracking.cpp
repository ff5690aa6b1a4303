#include "proprio/drivers/fake/tracking.hpp"

#include <glm/gtc/quaternion.hpp>

namespace proprio::drivers::fake {

bool TrackingJob::Run() const noexcept {
  if (!Validate()) return false;
  for (TrackedPose& p : *out) p.valid = false;
  BodyTruth truth;
  if (!motion->sample(t_ns, truth)) return false;
  const std::array<std::pair<DeviceRole, const Pose*>, 3> devices{{{DeviceRole::head, &truth.T_world_head},
                                                                   {DeviceRole::left_hand, &truth.T_world_left},
                                                                   {DeviceRole::right_hand, &truth.T_world_right}}};
  std::normal_distribution<float> pos_noise(0.0f, noise.position_sigma_m);
  std::normal_distribution<float> rot_noise(0.0f, noise.orientation_sigma_rad);
  for (std::size_t i = 0; i < devices.size(); ++i) {
    TrackedPose& p = (*out)[i];
    p.t_ns = t_ns;
    p.role = devices[i].first;
    p.T_world_device = *devices[i].second;
    if (rng != nullptr) {
      p.T_world_device.position_m += glm::vec3{pos_noise(*rng), pos_noise(*rng), pos_noise(*rng)};
      const glm::vec3 rv{rot_noise(*rng), rot_noise(*rng), rot_noise(*rng)};
      const float angle = glm::length(rv);
      if (angle > 0.0f)
        p.T_world_device.orientation = glm::normalize(glm::angleAxis(angle, rv / angle) * p.T_world_device.orientation);
    }
    p.valid = true;
  }
  return true;
}

}  // namespace proprio::drivers::fake
