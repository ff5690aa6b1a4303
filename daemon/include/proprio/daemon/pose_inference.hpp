// Positions for devices that have none, just before the solver runs: the neck model for a
// head without positional tracking, the arm model for a controller without it (an IMU-only
// device) or a lost one (unplugged: the arm hangs with the forearm forward, following the
// torso). Such devices get PROPRIO_SHM_DEV_POSITION_INFERRED; a lost head keeps its last
// pose. Inferred hands get zero linear velocity (the states are fresh copies each tick, so
// there is no previous output to difference). Runs on the solver thread on its own copies of the device states; no allocation.
#pragma once

#include <array>
#include <cstdint>

#include <glm/vec3.hpp>

#include "proprio/daemon/device_state.hpp"
#include "proprio/fusion/body_models.hpp"

namespace proprio::daemon {

// Frame flags the inference implies (PROPRIO_SHM_FRAME_HEAD_LOST, *_DEGRADED).
struct InferenceResult {
  std::uint32_t frame_flags = 0;
};

struct InferPositionsJob {
  const fusion::BodyLengths* lengths = nullptr;
  // Where the neck pivot is when the head has no tracked position (standing at the origin).
  glm::vec3 default_neck_pivot_world_m{0.0f, 1.56f, 0.0f};
  // head, left, right (nullptr: never seen). In: fused states; out: positions filled in.
  std::array<DeviceState*, 3> devices{};
  InferenceResult* result = nullptr;

  [[nodiscard]] bool Validate() const noexcept { return lengths != nullptr && result != nullptr; }
  bool Run() const noexcept;
};

}  // namespace proprio::daemon
