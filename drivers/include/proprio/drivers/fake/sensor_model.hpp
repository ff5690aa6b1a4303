// What a real IMU chip does to the truth: constant bias, white noise, quantisation to
// its LSB and clipping at its range. One AxisSensor per sensor (accel, gyro, mag).
#pragma once

#include <cstdint>

#include <glm/vec3.hpp>

#include "proprio/core/pose.hpp"

namespace proprio::drivers::fake {

inline constexpr float kGravity_mps2 = 9.80665f;  // standard gravity

struct AxisSensor {
  float lsb = 0.0f;                 // SI units per count; 0 = not quantised
  std::int32_t min_count = -32768;  // the chip's register range (clipping)
  std::int32_t max_count = 32767;
  float noise_sigma = 0.0f;         // white noise per sample, SI units
  glm::vec3 bias{0.0f};             // constant offset, SI units, chip axes
  [[nodiscard]] float range() const noexcept { return lsb * static_cast<float>(max_count); }
};

// Earth's field in the world frame: `strength_uT` with `dip_rad` below the horizon,
// horizontal part towards magnetic north = -Z (the direction the user faced at start).
struct EarthField {
  float strength_uT = 48.0f;
  float dip_rad = 1.04719755f;  // 60 degrees (mid-latitude northern hemisphere)
  glm::vec3 disturbance_uT{0.0f};  // uniform offset everywhere (e.g. steel in the building)
  // Optional local magnet (a speaker, a desk leg): a dipole at `magnet_position_m` with
  // moment `magnet_moment_uT_m3` (mu0/4pi * m, so 0.1 ~ a 1 A m^2 speaker magnet, 3.7 uT at
  // 0.3 m); B = (3 (m.r) r / |r|^2 - m) / |r|^3. Zero moment: no magnet.
  glm::vec3 magnet_position_m{0.0f};
  glm::vec3 magnet_moment_uT_m3{0.0f};
  // Earth's field plus the disturbances at world point p. Within 5 cm of the magnet the
  // field is held at its 5 cm value (a dipole is singular at its centre).
  [[nodiscard]] glm::vec3 world_uT(const glm::vec3& p_world_m = glm::vec3{0.0f}) const noexcept;
};

struct ImuModel {
  float rate_hz = 1000.0f;
  AxisSensor acc;   // m/s^2
  AxisSensor gyr;   // rad/s
  AxisSensor mag;   // uT
  bool has_mag = false;
  Pose T_device_imu;  // the chip's pose in the device frame (what fusion undoes)
};

// Real-device models (ranges and LSBs from ../shared/docs/devices.md: MPU-6500-style range
// codes; HMD at +-4 g = 8192 LSB/g, Index controller at +-8 g = 4096 LSB/g, both
// +-2000 deg/s). Noise and bias are typical MEMS figures, not measured values.
[[nodiscard]] ImuModel index_hmd_model() noexcept;
[[nodiscard]] ImuModel index_controller_model() noexcept;

}  // namespace proprio::drivers::fake
