// Internal: pieces the DualShock 4 and DualSense parsers share (the same kernel calibration,
// the same stick/trigger encoding, the same one-sample-per-report stream logic).
#pragma once

#include <algorithm>
#include <cstdint>

#include "../le.hpp"
#include "proprio/drivers/imu_sample.hpp"
#include "proprio/drivers/sony/ds_calibration.hpp"

namespace proprio::drivers::sony_detail {

using detail::le_i16;

// u8 stick (0..255, centre 128) to -1..1.
[[nodiscard]] inline float stick_axis(std::uint8_t v) noexcept {
  return std::clamp((static_cast<float>(v) - 128.0f) / 127.0f, -1.0f, 1.0f);
}
[[nodiscard]] inline float trigger_axis(std::uint8_t v) noexcept { return static_cast<float>(v) / 255.0f; }

// gyro int16 x3 at `gyro`, accel int16 x3 at `accel`, calibrated to SI.
inline void ds_imu_to_si(const std::uint8_t* gyro, const std::uint8_t* accel, const sony::DsSiScale& s,
                         ImuSample& out) noexcept {
  for (int axis = 0; axis < 3; ++axis) {
    const auto i = static_cast<std::size_t>(axis);
    out.gyr_radps[axis] = (static_cast<float>(le_i16(gyro + 2 * i)) - s.gyro_bias[i]) * s.gyro_scale[i];
    out.acc_mps2[axis] = (static_cast<float>(le_i16(accel + 2 * i)) - s.accel_bias[i]) * s.accel_scale[i];
  }
  out.has_mag = false;
}

}  // namespace proprio::drivers::sony_detail
