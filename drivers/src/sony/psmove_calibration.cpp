#include "proprio/drivers/sony/psmove_calibration.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <numbers>

#include "../le.hpp"

namespace proprio::drivers::sony {

namespace {

constexpr float kStandardGravity = 9.80665f;
constexpr double kRpmToRadps = 2.0 * std::numbers::pi / 60.0;

// Block tags per model, index = position in the blob.
constexpr std::array<std::uint8_t, 3> kZcm1Tags{0x00, 0x01, 0x82};
constexpr std::array<std::uint8_t, 2> kZcm2Tags{0x00, 0x81};

int zcm1_value(const std::uint8_t* blob, std::size_t offset) noexcept {
  return static_cast<int>(detail::le_u16(blob + offset)) - 0x8000;
}
int zcm2_value(const std::uint8_t* blob, std::size_t offset) noexcept {
  return detail::le_i16(blob + offset);
}
float le_f32(const std::uint8_t* p) noexcept { return std::bit_cast<float>(detail::le_u32(p)); }

bool set_accel_axis(PsMoveImuCalibration& c, std::size_t axis, int max, int min) noexcept {
  if (max <= min) return false;
  c.accel_bias[axis] = static_cast<float>(max + min) * 0.5f;
  c.accel_scale[axis] = 2.0f * kStandardGravity / static_cast<float>(max - min);
  return true;
}

bool set_gyro_axis(PsMoveImuCalibration& c, std::size_t axis, double reading, double rpm) noexcept {
  if (!std::isfinite(reading) || std::fabs(reading) < 1.0) return false;
  c.gyro_scale[axis] = static_cast<float>(rpm * kRpmToRadps / reading);
  return true;
}

}  // namespace

std::size_t psmove_calibration_blocks(PsMoveModel model) noexcept {
  return model == PsMoveModel::zcm1 ? kZcm1Tags.size() : kZcm2Tags.size();
}

PsMoveImuCalibration psmove_nominal_calibration(PsMoveModel model) noexcept {
  PsMoveImuCalibration c;
  const double gyro = model == PsMoveModel::zcm1 ? 80.0 * kRpmToRadps / 5400.0 : 90.0 * kRpmToRadps / 6800.0;
  for (std::size_t axis = 0; axis < 3; ++axis) {
    c.accel_scale[axis] = kStandardGravity / 4096.0f;
    c.gyro_scale[axis] = static_cast<float>(gyro);
  }
  return c;
}

ParseError PsMoveCalibrationAssembler::add_block(std::span<const std::uint8_t> block) noexcept {
  if (block.empty()) return ParseError::too_short;
  if (block[0] != kPsMoveCalibrationId) return ParseError::wrong_report_id;
  if (block.size() < kPsMoveCalibrationBlockSize) return ParseError::too_short;
  if (block.size() > kPsMoveCalibrationBlockSize) return ParseError::too_long;
  const std::span<const std::uint8_t> tags =
      model_ == PsMoveModel::zcm1 ? std::span<const std::uint8_t>(kZcm1Tags) : std::span<const std::uint8_t>(kZcm2Tags);
  std::size_t index = tags.size();
  for (std::size_t i = 0; i < tags.size(); ++i) {
    if (tags[i] == block[1]) index = i;
  }
  if (index == tags.size()) return ParseError::bad_value;
  if (index == 0) {
    std::memcpy(blob_.data(), block.data(), kPsMoveCalibrationBlockSize);
  } else {
    const std::size_t dst = kPsMoveCalibrationBlockSize + (index - 1) * (kPsMoveCalibrationBlockSize - 2);
    std::memcpy(blob_.data() + dst, block.data() + 2, kPsMoveCalibrationBlockSize - 2);
  }
  have_ = static_cast<std::uint8_t>(have_ | (1u << index));
  return ParseError::none;
}

bool PsMoveCalibrationAssembler::complete() const noexcept {
  const unsigned all = (1u << psmove_calibration_blocks(model_)) - 1u;
  return (have_ & all) == all;
}

ParseError PsMoveCalibrationAssembler::decode(PsMoveImuCalibration& out) const noexcept {
  if (!complete()) return ParseError::not_calibrated;
  const std::uint8_t* b = blob_.data();
  PsMoveImuCalibration c;
  bool ok = true;
  if (model_ == PsMoveModel::zcm1) {
    // vec3 offsets of the +-1 g readings for the axis each one isolates.
    constexpr std::array<std::size_t, 3> kMax{22, 28, 4};
    constexpr std::array<std::size_t, 3> kMin{10, 34, 16};
    constexpr std::array<std::size_t, 3> kRot{70, 78, 86};
    for (std::size_t axis = 0; axis < 3; ++axis) {
      ok = ok && set_accel_axis(c, axis, zcm1_value(b, kMax[axis] + 2 * axis), zcm1_value(b, kMin[axis] + 2 * axis));
      float fact = le_f32(b + 106 + 4 * axis);
      if (!std::isfinite(fact) || fact < 0.5f || fact > 2.0f) fact = 1.0f;  // near 1.0 on real pads
      const double reading = zcm1_value(b, kRot[axis] + 2 * axis) - zcm1_value(b, 42 + 2 * axis) * static_cast<double>(fact);
      ok = ok && set_gyro_axis(c, axis, reading, 80.0);
    }
  } else {
    constexpr std::array<std::size_t, 3> kMax{2, 14, 26};
    constexpr std::array<std::size_t, 3> kMin{8, 20, 32};
    constexpr std::array<std::size_t, 3> kPos{48, 54, 60};
    constexpr std::array<std::size_t, 3> kNeg{66, 72, 78};
    for (std::size_t axis = 0; axis < 3; ++axis) {
      ok = ok && set_accel_axis(c, axis, zcm2_value(b, kMax[axis] + 2 * axis), zcm2_value(b, kMin[axis] + 2 * axis));
      const double reading = (zcm2_value(b, kPos[axis] + 2 * axis) - zcm2_value(b, kNeg[axis] + 2 * axis)) / 2.0;
      ok = ok && set_gyro_axis(c, axis, reading, 90.0);
      c.gyro_bias[axis] = static_cast<float>(zcm2_value(b, 38 + 2 * axis));
    }
  }
  if (!ok) return ParseError::bad_value;
  out = c;
  return ParseError::none;
}

}  // namespace proprio::drivers::sony
