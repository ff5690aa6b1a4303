// IMU calibration of the DualShock 4 and DualSense, decoded from their calibration feature
// reports exactly as Linux drivers/hid/hid-playstation.c does (dualshock4_get_calibration_data,
// dualsense_get_calibration_data, kernel >= 6.3), so our numbers equal the kernel selftest's.
//
// Feature reports (offsets include the report id; int16 little-endian):
//   DS4 USB 0x02, 37 B | DS4 BT 0x05, 41 B (CRC32 seed 0xA3 in 37..40) | DualSense 0x05, 41 B
//   1,3,5 gyro pitch/yaw/roll bias; 7..17 gyro plus/minus per axis, ordered
//   p+ p- y+ y- r+ r- (DS4 USB, DualSense) or p+ y+ r+ p- y- r- (DS4 BT);
//   19,21 gyro speed plus/minus; 23..33 accel x+ x- y+ y- z+ z-.
// Kernel math: calibrated = (raw - bias) * numer / denom, in 1/8192 g and 1/1024 deg/s.
//   accel: range = plus - minus; bias = plus - range / 2; numer = 2 * 8192; denom = range
//   gyro:  bias = 0; numer = (speed+ + speed-) * 1024; denom = |plus - bias| + |minus - bias|
//   an axis with denom == 0 falls back to bias 0, numer = full range, denom = 32767.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "proprio/drivers/parser.hpp"

namespace proprio::drivers::sony {

inline constexpr int kDsAccelResPerG = 8192;      // DS4_ACC_RES_PER_G / DS_ACC_RES_PER_G
inline constexpr int kDsGyroResPerDegS = 1024;    // DS4_GYRO_RES_PER_DEG_S
inline constexpr int kDsAccelRange = 4 * kDsAccelResPerG;       // fallback numer (DS4_ACC_RANGE)
inline constexpr int kDsGyroRange = 2048 * kDsGyroResPerDegS;   // fallback numer (DS4_GYRO_RANGE)

inline constexpr std::uint8_t kDs4CalibrationUsbId = 0x02;
inline constexpr std::size_t kDs4CalibrationUsbSize = 37;
inline constexpr std::uint8_t kDs4CalibrationBtId = 0x05;
inline constexpr std::size_t kDs4CalibrationBtSize = 41;
inline constexpr std::uint8_t kDualSenseCalibrationId = 0x05;
inline constexpr std::size_t kDualSenseCalibrationSize = 41;

enum class CalibrationReportKind : std::uint8_t {
  ds4_usb,        // DS4 feature 0x02
  ds4_bt,         // DS4 feature 0x05 over Bluetooth (CRC checked)
  dualsense_usb,  // DualSense feature 0x05 (no CRC)
  dualsense_bt,   // DualSense feature 0x05 over Bluetooth (CRC checked)
};

// The raw int16 fields, re-ordered to one layout whatever the report order was.
// Axis index 0 = pitch (x), 1 = yaw (y), 2 = roll (z).
struct DsCalibrationFields {
  std::array<std::int16_t, 3> gyro_bias{};
  std::array<std::int16_t, 3> gyro_plus{};
  std::array<std::int16_t, 3> gyro_minus{};
  std::int16_t gyro_speed_plus = 0;
  std::int16_t gyro_speed_minus = 0;
  std::array<std::int16_t, 3> acc_plus{};
  std::array<std::int16_t, 3> acc_minus{};
};

// One axis as the kernel keeps it (struct ps_calibration_data).
struct DsAxisCalibration {
  std::int16_t bias = 0;
  std::int32_t numer = 1;
  std::int32_t denom = 1;
};

struct DsImuCalibration {
  std::array<DsAxisCalibration, 3> accel{};  // result unit 1/8192 g
  std::array<DsAxisCalibration, 3> gyro{};   // result unit 1/1024 deg/s
};

// Splits a calibration feature report into its fields. Checks id, size and (BT) the CRC.
[[nodiscard]] ParseError decode_ds_calibration_fields(std::span<const std::uint8_t> report,
                                                      CalibrationReportKind kind,
                                                      DsCalibrationFields& out) noexcept;

// The kernel's bias/numer/denom from the fields (total: a zero range uses the fallback).
[[nodiscard]] DsImuCalibration ds_calibration_from_fields(const DsCalibrationFields& f) noexcept;

// What the kernel uses for an axis whose calibration is unusable; also our default before a
// calibration report was read (raw accel 8192 LSB/g, raw gyro 16 LSB per deg/s).
[[nodiscard]] DsImuCalibration ds_fallback_calibration() noexcept;

// The kernel's integer result, mult_frac(numer, raw - bias, denom) (the evdev value).
[[nodiscard]] std::int32_t ds_apply_kernel(const DsAxisCalibration& c, std::int16_t raw) noexcept;

// Precomputed float factors to SI: value = (raw - bias) * scale (m/s^2 or rad/s).
struct DsSiScale {
  std::array<float, 3> accel_bias{};
  std::array<float, 3> accel_scale{};
  std::array<float, 3> gyro_bias{};
  std::array<float, 3> gyro_scale{};
};
[[nodiscard]] DsSiScale ds_si_scale(const DsImuCalibration& c) noexcept;

}  // namespace proprio::drivers::sony
