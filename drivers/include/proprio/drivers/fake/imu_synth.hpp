// ImuSynthJob: from a device's true trajectory, what its IMU chip reports at one instant.
// Gyro = body-frame angular rate from the orientation change; accelerometer = specific
// force R_imu_world (a_world + g up), so a chip at rest reads +9.81 m/s^2 along its up;
// magnetometer = Earth's field in chip axes. Then bias, seeded noise, LSB, clipping.
#pragma once

#include <array>
#include <cstdint>
#include <random>

#include "proprio/drivers/fake/motion_source.hpp"
#include "proprio/drivers/fake/sensor_model.hpp"
#include "proprio/drivers/imu_sample.hpp"

namespace proprio::drivers::fake {

enum class BodyPart : std::uint8_t { head, left_hand, right_hand };

[[nodiscard]] const Pose& device_pose(const BodyTruth& t, BodyPart part) noexcept;

struct SynthSample {
  ImuSample truth;    // noise-free, unquantised, chip axes (t_ns = motion time)
  ImuSample reading;  // what the chip reports: bias + noise, quantised and clipped, SI
  std::array<std::int32_t, 3> acc_counts{};  // `reading` in register counts
  std::array<std::int32_t, 3> gyr_counts{};
  std::array<std::int32_t, 3> mag_counts{};
  bool clipped = false;  // some axis hit its range
};

struct ImuSynthJob {
  // Inputs.
  const MotionSource* motion = nullptr;
  BodyPart part = BodyPart::head;
  const ImuModel* model = nullptr;
  EarthField field{};
  std::int64_t t_ns = 0;
  // Central-difference step: 10 ms resolves human motion (< 10 Hz) while keeping float
  // rounding in positions far below the accelerometer LSB.
  std::int64_t step_ns = 10'000'000;
  std::mt19937_64* rng = nullptr;  // nullptr: no noise
  // Output.
  SynthSample* out = nullptr;

  [[nodiscard]] bool Validate() const noexcept;
  // False (out untouched) when invalid or when the motion has no truth at t_ns.
  bool Run() const noexcept;
};

// Quantise one axis triple: counts = clamp(round(v / lsb)), SI back from the counts.
glm::vec3 quantise(const AxisSensor& s, const glm::vec3& v, std::array<std::int32_t, 3>& counts, bool& clipped) noexcept;

}  // namespace proprio::drivers::fake
