// Translates between the solver's C++ types and the C shm contract: the topology section
// (bones, rest pose, calibration, devices) and one frame per solver tick.
#pragma once

#include <array>
#include <cstdint>

#include "proprio/daemon/device_state.hpp"
#include "proprio/drivers/device.hpp"
#include "proprio/ik/body_io.hpp"
#include "proprio/ik/skeleton.hpp"
#include "proprio/shm.h"

namespace proprio::daemon {

// T-pose of the model in its own frame (floor under the hips, x right, y up, -z forward),
// bone orientations identity: the reference every published joint rotation is relative to.
[[nodiscard]] std::array<Pose, ik::kBoneCount> rest_pose_model(const ik::BodyDimensions& body) noexcept;

struct TopologyInput {
  const ik::BodyDimensions* body = nullptr;
  ik::Calibration calibration{};
  std::array<const drivers::DeviceIdentity*, PROPRIO_SHM_DEVICE_COUNT> devices{};  // nullptr = empty
  bool fake = false;
};

void build_topology(const TopologyInput& in, proprio_shm_topology& out) noexcept;

struct FrameInput {
  const ik::BodyOutput* body = nullptr;
  std::array<const DeviceState*, PROPRIO_SHM_DEVICE_COUNT> devices{};  // nullptr = empty slot
  std::int64_t sample_time_ns = 0;
  std::int64_t publish_time_ns = 0;
  std::uint32_t frame_flags = 0;
  std::int64_t source_frame = -1;
};

// Fills every field but frame_number (the writer stamps it). No allocation.
void build_frame(const FrameInput& in, proprio_shm_frame& out) noexcept;

// glm <-> contract pose, quaternion stored x, y, z, w.
[[nodiscard]] proprio_shm_pose to_shm(const Pose& pose, std::uint32_t flags) noexcept;
[[nodiscard]] Pose from_shm(const proprio_shm_pose& pose) noexcept;

}  // namespace proprio::daemon
