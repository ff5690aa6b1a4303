// PS VR IMU calibration pages: control-interface replies 0x86 (64 B) for pages 0..4, asked
// for with output report 81 00 aa 08 86 <page> 00 00 00 00 00 00. Each page: 0 id 0x86,
// 1 page, 2 magic 0xAA, 3 length 0x3C, 4..5 (fc 00), 6..63 58 data bytes. The pages
// concatenate to 290 bytes of little-endian float32 vec3 fields, one every 16 bytes
// (layout: Monado psvr_device.c calibration union; data: PSVRFramework issue #15).
// Monado uses the +-1 g readings: scale = 2 / (pos - neg), offset = (pos + neg) / 2.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include <glm/vec3.hpp>

#include "proprio/drivers/parser.hpp"

namespace proprio::drivers::sony {

inline constexpr std::uint8_t kPsvrCalibrationId = 0x86;
inline constexpr std::size_t kPsvrCalibrationPageSize = 64;
inline constexpr std::size_t kPsvrCalibrationPages = 5;
inline constexpr std::size_t kPsvrCalibrationPageData = 58;
inline constexpr std::size_t kPsvrCalibrationBlobSize = kPsvrCalibrationPages * kPsvrCalibrationPageData;  // 290

struct PsvrCalibration {
  std::array<std::uint8_t, kPsvrCalibrationBlobSize> blob{};

  // float32 vec3 at a byte offset of the blob (zero vector when out of range).
  [[nodiscard]] glm::vec3 vec3_at(std::size_t offset) const noexcept;

  // Named fields (offsets per Monado; accel in g).
  [[nodiscard]] glm::vec3 accel_pos_x() const noexcept { return vec3_at(128); }
  [[nodiscard]] glm::vec3 accel_neg_x() const noexcept { return vec3_at(96); }
  [[nodiscard]] glm::vec3 accel_pos_y() const noexcept { return vec3_at(80); }
  [[nodiscard]] glm::vec3 accel_neg_y() const noexcept { return vec3_at(112); }
  [[nodiscard]] glm::vec3 accel_pos_z() const noexcept { return vec3_at(144); }
  [[nodiscard]] glm::vec3 accel_neg_z() const noexcept { return vec3_at(160); }
  [[nodiscard]] glm::vec3 gyro_pos_x() const noexcept { return vec3_at(192); }
  [[nodiscard]] glm::vec3 gyro_neg_y() const noexcept { return vec3_at(176); }
  [[nodiscard]] glm::vec3 gyro_neg_z() const noexcept { return vec3_at(208); }

  // Per-axis accel correction in g: corrected = (reading - offset) * scale.
  [[nodiscard]] glm::vec3 accel_scale() const noexcept;
  [[nodiscard]] glm::vec3 accel_offset() const noexcept;
};

// Assembles the five pages (any order, each exactly once). Checks id, size, magic, length
// and page number; too_short/too_long/wrong_report_id/bad_value as appropriate, and
// not_calibrated when a page is missing.
[[nodiscard]] ParseError decode_psvr_calibration(std::span<const std::span<const std::uint8_t>> pages,
                                                 PsvrCalibration& out) noexcept;

}  // namespace proprio::drivers::sony
