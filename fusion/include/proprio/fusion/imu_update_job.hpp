// Per-device fusion step, ozz-animation style: the caller owns every buffer, Validate()
// checks the inputs, Run() feeds the new samples to the filter and writes the device's
// orientation and angular velocity in the world frame. No allocation, no exceptions.
#pragma once

#include <span>

#include "proprio/drivers/imu_sample.hpp"
#include "proprio/fusion/device_pose.hpp"
#include "proprio/fusion/frames.hpp"
#include "proprio/fusion/imu_filter.hpp"

namespace proprio::fusion {

struct ImuUpdateJob {
  // Inputs.
  std::span<const drivers::ImuSample> samples;  // oldest first, sensor frame
  const ImuMount* mount = nullptr;              // IMU pose inside the device
  bool use_mag = true;                          // 9D when the device has a magnetometer
  // State, updated in place.
  ImuFilter* filter = nullptr;
  // Output: orientation, angular velocity (world), flags and t_ns. Position and linear
  // velocity are left untouched (the neck/arm models or a tracker fill them).
  DevicePose* output = nullptr;

  [[nodiscard]] bool Validate() const noexcept;
  // Returns false (and writes nothing) when Validate() fails.
  bool Run() const noexcept;
};

}  // namespace proprio::fusion
