#include "proprio/fusion/body_models.hpp"

#include <cmath>

#include "proprio/core/pose.hpp"

namespace proprio::fusion {

BodyLengths BodyLengths::from_height(float height_m) noexcept {
  const float h = std::isfinite(height_m) && height_m > 0.5f && height_m < 2.6f ? height_m : 1.75f;
  BodyLengths l;
  l.eye_height_m = 0.936f * h;
  l.neck_to_eye_up_m = 0.043f * h;
  l.neck_to_eye_forward_m = 0.046f * h;
  l.shoulder_width_m = 0.259f * h;
  l.neck_to_shoulder_down_m = 0.086f * h;
  l.upper_arm_m = 0.186f * h;
  l.forearm_m = 0.146f * h;
  return l;
}

glm::quat yaw_only(const glm::quat& q_world) noexcept {
  // Project the device's forward (-Z) onto the horizontal plane; heading of that vector.
  const glm::vec3 f = q_world * kForward;
  const float n = std::sqrt(f.x * f.x + f.z * f.z);
  if (!(n > 1e-6f)) {
    // Looking straight up or down: use the up vector's horizontal part instead.
    const glm::vec3 u = q_world * kUp;
    const float nu = std::sqrt(u.x * u.x + u.z * u.z);
    if (!(nu > 1e-6f)) return {1.0f, 0.0f, 0.0f, 0.0f};
    const float sign = f.y < 0.0f ? 1.0f : -1.0f;  // looking down: up vector points forward
    return glm::angleAxis(std::atan2(-sign * u.x, -sign * u.z), kUp);
  }
  return glm::angleAxis(std::atan2(-f.x, -f.z), kUp);
}

bool NeckModelJob::Validate() const noexcept { return lengths != nullptr && head != nullptr; }

bool NeckModelJob::Run() const noexcept {
  if (!Validate()) return false;
  const glm::vec3 eye_from_pivot_head(0.0f, lengths->neck_to_eye_up_m, -lengths->neck_to_eye_forward_m);
  const glm::vec3 lever_world = head->T_world_device.orientation * eye_from_pivot_head;
  head->T_world_device.position_m = neck_pivot_world_m + lever_world;
  head->linear_velocity_mps = glm::cross(head->angular_velocity_radps, lever_world);
  head->flags |= kPosePositionInferred;
  return true;
}

bool ArmModelJob::Validate() const noexcept {
  return lengths != nullptr && head != nullptr && controller != nullptr && dt_s >= 0.0f;
}

bool ArmModelJob::Run() const noexcept {
  if (!Validate()) return false;
  const BodyLengths& l = *lengths;
  const float sx = side == Side::right ? 1.0f : -1.0f;
  const glm::quat q_torso = yaw_only(head->T_world_device.orientation);
  const glm::vec3 shoulder =
      neck_pivot_world_m +
      q_torso * glm::vec3(sx * 0.5f * l.shoulder_width_m, -l.neck_to_shoulder_down_m, 0.0f);
  // Controller rotation relative to the torso, split between shoulder and elbow.
  const glm::quat q_rel = glm::normalize(glm::conjugate(q_torso) * controller->T_world_device.orientation);
  const glm::quat q_upper = glm::slerp(glm::quat(1.0f, 0.0f, 0.0f, 0.0f), q_rel, l.elbow_follow);
  // Rest pose: upper arm hanging down, forearm pointing forward like the controller.
  const glm::vec3 elbow = shoulder + q_torso * (q_upper * glm::vec3(0.0f, -l.upper_arm_m, 0.0f));
  const glm::vec3 wrist = elbow + q_torso * (q_rel * glm::vec3(0.0f, 0.0f, -l.forearm_m));
  if (dt_s > 0.0f && (controller->flags & kPosePositionInferred) != 0) {
    controller->linear_velocity_mps = (wrist - controller->T_world_device.position_m) / dt_s;
  } else {
    controller->linear_velocity_mps = glm::vec3(0.0f);
  }
  controller->T_world_device.position_m = wrist;
  controller->flags |= kPosePositionInferred;
  if (joints != nullptr) *joints = ArmJoints{shoulder, elbow, wrist};
  return true;
}

}  // namespace proprio::fusion
