// Per-controller-model placement of the hand: where the wrist joint and the palm sit in
// the controller's frame, and which way the forearm leaves the wrist (the elbow pole).
// Offsets are for the right hand; the left hand mirrors x.
#pragma once

#include <cstdint>

#include <glm/vec3.hpp>

#include "proprio/core/pose.hpp"

namespace proprio::ik {

enum class ControllerModel : std::uint8_t {
  wrist_marker,   // the tracked point *is* the wrist (mocap, bvh_eval export)
  valve_index,
  oculus_touch,
  vive_wand,
};

struct HandOffset {
  glm::vec3 wrist_in_device_m{0.0f};  // wrist joint in the controller frame
  glm::vec3 palm_in_device_m{0.0f};   // palm centre in the controller frame
  // Unit direction wrist -> elbow in the controller frame when the hand holds it naturally.
  glm::vec3 forearm_in_device{0.0f, 0.0f, 1.0f};
};

// Offsets for a model (right hand). Approximate figures from the controllers' published
// geometry (grip axis tilted ~40 deg from the aim axis on Touch/Index); the wrist marker
// is defined with its axes equal to the canonical ones in a relaxed stand, arms hanging.
[[nodiscard]] HandOffset OffsetFor(ControllerModel model) noexcept;

// The same offset for the left hand (x mirrored).
[[nodiscard]] HandOffset Mirrored(const HandOffset& right) noexcept;

// Wrist pose in the world from the controller pose.
[[nodiscard]] glm::vec3 WristFromDevice(const Pose& T_world_device, const HandOffset& o) noexcept;

// Where the elbow lies according to the hand's orientation (world direction, unit).
[[nodiscard]] glm::vec3 ForearmDirection(const Pose& T_world_device, const HandOffset& o) noexcept;

}  // namespace proprio::ik
