// What fusion publishes per device: its pose in the world frame (+Y up, -Z forward, metres)
// with velocities for prediction, and the filter's flags.
#pragma once

#include <cstdint>

#include <glm/vec3.hpp>

#include "proprio/core/pose.hpp"

namespace proprio::fusion {

enum DevicePoseFlag : std::uint32_t {
  kPoseOrientationValid = 1u << 0,
  kPoseAtRest = 1u << 1,
  kPoseMagDisturbed = 1u << 2,
  kPoseBiasConverged = 1u << 3,
  kPoseHeadingFromMag = 1u << 4,  // 9D heading (else 6D: arbitrary but drift-compensated)
  kPosePositionInferred = 1u << 5,  // position from the neck/arm model, not measured
};

struct DevicePose {
  std::int64_t t_ns = 0;                   // time of the newest sample used
  Pose T_world_device{};
  glm::vec3 linear_velocity_mps{0.0f};     // world frame
  glm::vec3 angular_velocity_radps{0.0f};  // world frame
  std::uint32_t flags = 0;                 // DevicePoseFlag bits
};

}  // namespace proprio::fusion
