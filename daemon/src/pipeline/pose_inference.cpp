#include "proprio/daemon/pose_inference.hpp"

#include "proprio/fusion/device_pose.hpp"
#include "proprio/shm.h"

namespace proprio::daemon {

namespace {

constexpr std::uint32_t kConnected = PROPRIO_SHM_DEV_CONNECTED;
constexpr std::uint32_t kOrientation = PROPRIO_SHM_DEV_ORIENTATION_TRACKED;
constexpr std::uint32_t kPosition = PROPRIO_SHM_DEV_POSITION_TRACKED;
constexpr std::uint32_t kInferred = PROPRIO_SHM_DEV_POSITION_INFERRED;

bool live(const DeviceState& s) { return (s.status & kConnected) != 0; }
bool tracked(const DeviceState& s) { return live(s) && (s.status & kPosition) != 0; }

fusion::DevicePose as_pose(const DeviceState& s) {
  fusion::DevicePose p;
  p.t_ns = s.sample_time_ns;
  p.T_world_device = s.T_world_device;
  p.linear_velocity_mps = s.linear_velocity_mps;
  p.angular_velocity_radps = s.angular_velocity_radps;
  p.flags = (s.status & kInferred) ? fusion::kPosePositionInferred : 0u;
  return p;
}

}  // namespace

bool InferPositionsJob::Run() const noexcept {
  if (!Validate()) return false;
  result->frame_flags = 0;
  const fusion::BodyLengths& l = *lengths;
  const glm::vec3 eye_from_pivot(0.0f, l.neck_to_eye_up_m, -l.neck_to_eye_forward_m);

  // Head: tracked -> the pivot follows it; orientation only -> neck model; lost -> held.
  glm::vec3 pivot = default_neck_pivot_world_m;
  DeviceState* head = devices[0];
  if (head != nullptr) {
    if (tracked(*head)) {
      pivot = head->T_world_device.position_m - head->T_world_device.orientation * eye_from_pivot;
    } else if (live(*head) && (head->status & kOrientation) != 0) {
      fusion::DevicePose p = as_pose(*head);
      fusion::NeckModelJob neck{&l, pivot, &p};
      neck.Run();
      head->T_world_device.position_m = p.T_world_device.position_m;
      head->linear_velocity_mps = p.linear_velocity_mps;
      head->status |= kInferred;
    } else if (!live(*head)) {
      pivot = head->T_world_device.position_m - head->T_world_device.orientation * eye_from_pivot;
      head->linear_velocity_mps = glm::vec3(0.0f);
      head->angular_velocity_radps = glm::vec3(0.0f);
      head->status |= kInferred;  // the last pose, held
      result->frame_flags |= PROPRIO_SHM_FRAME_HEAD_LOST;
    }
  }

  // Hands: anything without a tracked position comes from the arm model.
  const fusion::DevicePose head_pose = head != nullptr ? as_pose(*head) : fusion::DevicePose{};
  for (std::size_t i = 1; i < 3; ++i) {
    DeviceState* hand = devices[i];
    const std::uint32_t degraded = i == 1 ? PROPRIO_SHM_FRAME_LEFT_DEGRADED : PROPRIO_SHM_FRAME_RIGHT_DEGRADED;
    if (hand == nullptr) {
      result->frame_flags |= degraded;
      continue;
    }
    if (tracked(*hand)) {
      hand->status &= ~kInferred;
      continue;
    }
    result->frame_flags |= degraded;
    fusion::DevicePose p = as_pose(*hand);
    if (!live(*hand) || (hand->status & kOrientation) == 0) {
      // Lost: nothing says where the controller points; hang the arm, forearm forward.
      p.T_world_device.orientation = fusion::yaw_only(head_pose.T_world_device.orientation);
      p.angular_velocity_radps = glm::vec3(0.0f);
    }
    fusion::ArmModelJob arm{&l, i == 1 ? fusion::Side::left : fusion::Side::right, pivot, &head_pose, 0.0f, &p,
                            nullptr};
    arm.Run();
    hand->T_world_device = p.T_world_device;
    hand->linear_velocity_mps = p.linear_velocity_mps;
    hand->angular_velocity_radps = p.angular_velocity_radps;
    hand->status |= kInferred;
  }
  return true;
}

}  // namespace proprio::daemon
