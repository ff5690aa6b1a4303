// PlayStation Move IMU calibration from feature report 0x10 (49 B blocks; id, block tag, data).
// ZCM1 (054c:03d5) sends three blocks (tags 0x00, 0x01, 0x82), ZCM2 (054c:0c5e) two (0x00,
// 0x81). Blocks concatenate into one blob: block 0 whole, later blocks without their 2-byte
// header (ZCM1 143 B, ZCM2 96 B). Field offsets in the blob (layout: Monado psmv_driver.c,
// psmoveapi psmove_calibration.c, moveonpc wiki "Calibration data"):
//   ZCM1 (u16 - 0x8000): accel readings at +-1 g per axis, each a vec3: max_z 4, min_x 10,
//        min_z 16, max_x 22, max_y 28, min_y 34; gyro bias 42; gyro at 80 rpm about x 70,
//        y 78, z 86; gyro_fact float32 x3 at 106 (moveonpc: scales the bias before it is
//        subtracted from the 80 rpm reading).
//   ZCM2 (int16): accel max_x 2, min_x 8, max_y 14, min_y 20, max_z 26, min_z 32; gyro bias
//        38; gyro at +90 rpm about x/y/z 48/54/60, at -90 rpm 66/72/78.
// Result per axis: SI = (raw - bias) * scale. Accel bias = (max + min) / 2 and scale =
// 2 g / (max - min) (psmoveapi); gyro scale = rate / reading (80 rpm ZCM1, 90 rpm ZCM2).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "proprio/drivers/parser.hpp"

namespace proprio::drivers::sony {

enum class PsMoveModel : std::uint8_t { zcm1, zcm2 };

inline constexpr std::uint8_t kPsMoveCalibrationId = 0x10;
inline constexpr std::size_t kPsMoveCalibrationBlockSize = 49;
inline constexpr std::size_t kPsMoveZcm1BlobSize = 3 * kPsMoveCalibrationBlockSize - 2 * 2;  // 143
inline constexpr std::size_t kPsMoveZcm2BlobSize = 2 * kPsMoveCalibrationBlockSize - 2;      // 96

struct PsMoveImuCalibration {
  std::array<float, 3> accel_bias{};   // raw counts (after the ZCM1 0x8000 offset)
  std::array<float, 3> accel_scale{};  // m/s^2 per count
  std::array<float, 3> gyro_bias{};    // raw counts
  std::array<float, 3> gyro_scale{};   // rad/s per count
};

// Typical values when no calibration was read: +-1 g = +-4096 counts on both models, gyro
// ~5400 counts at 80 rpm (ZCM1) and ~6800 counts at 90 rpm (ZCM2), bias 0. These are the
// magnitudes of the published example calibration blocks (moveonpc wiki), not a device's own.
[[nodiscard]] PsMoveImuCalibration psmove_nominal_calibration(PsMoveModel model) noexcept;

[[nodiscard]] std::size_t psmove_calibration_blocks(PsMoveModel model) noexcept;

// Collects the 0x10 blocks (in any order) and decodes the blob once all have arrived.
class PsMoveCalibrationAssembler {
 public:
  explicit PsMoveCalibrationAssembler(PsMoveModel model) noexcept : model_(model) {}

  // Checks id 0x10, size 49 and the block tag; keeps the block. A repeated block replaces
  // the earlier copy.
  ParseError add_block(std::span<const std::uint8_t> block) noexcept;
  [[nodiscard]] bool complete() const noexcept;
  // Decodes the blob; bad_value when a range is zero/negative or a number is not finite.
  ParseError decode(PsMoveImuCalibration& out) const noexcept;
  void reset() noexcept { have_ = 0; }

 private:
  PsMoveModel model_;
  std::array<std::uint8_t, kPsMoveZcm1BlobSize> blob_{};
  std::uint8_t have_ = 0;  // bit i = block i present
};

}  // namespace proprio::drivers::sony
