// The simulated 6-DoF tracking channel: IMUs alone have no position, so the fake rig also
// reports each device's pose at 90 Hz (like lighthouse or camera tracking), with small
// seeded noise. A struct stream, not HID.
#pragma once

#include <array>
#include <cstdint>
#include <random>

#include "proprio/drivers/device.hpp"
#include "proprio/drivers/fake/motion_source.hpp"

namespace proprio::drivers::fake {

struct TrackedPose {
  std::int64_t t_ns = 0;  // motion time the pose was measured at
  DeviceRole role = DeviceRole::unknown;
  Pose T_world_device;
  bool valid = false;
};

struct TrackingNoise {
  float position_sigma_m = 0.0005f;       // 0.5 mm
  float orientation_sigma_rad = 0.0017f;  // 0.1 degree
};

struct TrackingJob {
  // Inputs.
  const MotionSource* motion = nullptr;
  std::int64_t t_ns = 0;
  TrackingNoise noise{};
  std::mt19937_64* rng = nullptr;  // nullptr: exact poses
  // Output: head, left hand, right hand.
  std::array<TrackedPose, 3>* out = nullptr;

  [[nodiscard]] bool Validate() const noexcept { return motion != nullptr && out != nullptr; }
  // False when invalid or the motion has no truth at t_ns (then every pose is invalid).
  bool Run() const noexcept;
};

inline constexpr std::int64_t kTrackingPeriodNs = 1'000'000'000 / 90;

}  // namespace proprio::drivers::fake
