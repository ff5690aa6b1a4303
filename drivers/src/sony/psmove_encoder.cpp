#include "proprio/drivers/sony/psmove_encoder.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include "../le.hpp"
#include "proprio/drivers/sony/psmove_layout.hpp"
#include "psmove_pack.hpp"

namespace proprio::drivers::sony {

namespace {

bool finite3(const glm::vec3& v) noexcept {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool usable(const std::array<float, 3>& scale, const std::array<float, 3>& bias) noexcept {
  for (std::size_t i = 0; i < 3; ++i) {
    if (!std::isfinite(scale[i]) || scale[i] == 0.0f || !std::isfinite(bias[i])) return false;
  }
  return true;
}

// SI value -> offset-binary u16 count, rounded and clamped.
std::uint16_t to_counts(float si, float scale, float bias) noexcept {
  const double counts = std::nearbyint(static_cast<double>(si) / scale + bias) + psmove::kZcm1ZeroOffset;
  return static_cast<std::uint16_t>(std::clamp(counts, 0.0, 65535.0));
}

void put_vec(std::uint8_t* p, const glm::vec3& si, const std::array<float, 3>& scale,
             const std::array<float, 3>& bias) noexcept {
  for (int axis = 0; axis < 3; ++axis) {
    const auto i = static_cast<std::size_t>(axis);
    detail::put_le_u16(p + 2 * i, to_counts(si[axis], scale[i], bias[i]));
  }
}

std::uint8_t trigger_byte(float v) noexcept {
  if (!(v > 0.0f)) return 0;  // also catches NaN
  return static_cast<std::uint8_t>(std::lround(std::min(v, 1.0f) * 255.0f));
}

}  // namespace

bool PsMoveZcm1EncodeJob::Validate() const noexcept {
  if (output.size() < psmove::kInputReportSize) return false;
  if (!usable(calibration.accel_scale, calibration.accel_bias)) return false;
  if (!usable(calibration.gyro_scale, calibration.gyro_bias)) return false;
  for (const ImuSample& s : samples) {
    if (!finite3(s.acc_mps2) || !finite3(s.gyr_radps)) return false;
  }
  return finite3(samples[1].mag_uT);
}

bool PsMoveZcm1EncodeJob::Run() const noexcept {
  if (!Validate()) return false;
  std::uint8_t* r = output.data();
  std::memset(r, 0, psmove::kInputReportSize);
  r[0] = psmove::kInputReportId;
  r[1] = static_cast<std::uint8_t>(buttons >> 24);
  r[2] = static_cast<std::uint8_t>(buttons >> 16);
  r[3] = static_cast<std::uint8_t>(buttons >> 8);
  r[4] = static_cast<std::uint8_t>((buttons & 0xF0u) | (seq & 0x0Fu));
  r[psmove::kTrigger1] = trigger_byte(trigger[0]);
  r[psmove::kTrigger2] = trigger_byte(trigger[1]);
  std::memset(r + 7, 0x7F, 4);  // "always 0x7F7F7F7F" (moveonpc)

  // Floor to whole ticks, then keep the low 16 bits the device sends.
  const std::int64_t ticks = samples[1].t_ns >= 0 ? samples[1].t_ns / psmove::kTickPeriod.ns_num
                                                  : (samples[1].t_ns + 1) / psmove::kTickPeriod.ns_num - 1;
  const auto ticks16 = static_cast<std::uint16_t>(static_cast<std::uint64_t>(ticks) & 0xFFFFu);
  r[psmove::kTimestampHigh] = static_cast<std::uint8_t>(ticks16 >> 8);
  r[psmove::kTimestampLow] = static_cast<std::uint8_t>(ticks16 & 0xFFu);
  r[psmove::kBattery] = battery;

  put_vec(r + psmove::kAccel1, samples[0].acc_mps2, calibration.accel_scale, calibration.accel_bias);
  put_vec(r + psmove::kAccel2, samples[1].acc_mps2, calibration.accel_scale, calibration.accel_bias);
  put_vec(r + psmove::kGyro1, samples[0].gyr_radps, calibration.gyro_scale, calibration.gyro_bias);
  put_vec(r + psmove::kGyro2, samples[1].gyr_radps, calibration.gyro_scale, calibration.gyro_bias);

  std::array<int, 3> mag{};
  for (int axis = 0; axis < 3; ++axis) {
    const double counts = std::nearbyint(static_cast<double>(samples[1].mag_uT[axis]) / psmove::kMagMicroteslaPerCount);
    mag[static_cast<std::size_t>(axis)] = static_cast<int>(std::clamp(counts, double{psmove::kMagMin}, double{psmove::kMagMax}));
  }
  sony_detail::pack_temp_mag(r + psmove::kTempMag, temperature, mag);
  return true;
}

namespace {

constexpr double kOneG = 9.80665;
constexpr double kRpm80Radps = 80.0 * 2.0 * 3.14159265358979323846 / 60.0;

// The readings the blob must hold for `c`, in counts (before the 0x8000 offset).
struct Zcm1Readings {
  std::array<double, 3> accel_max{}, accel_min{}, gyro_80rpm{};
};

Zcm1Readings zcm1_readings(const PsMoveImuCalibration& c) noexcept {
  Zcm1Readings r;
  for (std::size_t i = 0; i < 3; ++i) {
    const double half_range = kOneG / c.accel_scale[i];
    r.accel_max[i] = std::nearbyint(c.accel_bias[i] + half_range);
    r.accel_min[i] = std::nearbyint(c.accel_bias[i] - half_range);
    r.gyro_80rpm[i] = std::nearbyint(kRpm80Radps / c.gyro_scale[i]);
  }
  return r;
}

bool fits(double counts) noexcept { return counts >= -32768.0 && counts <= 32767.0; }

void put_axis(std::uint8_t* blob, std::size_t vec_offset, std::size_t axis, double counts) noexcept {
  detail::put_le_u16(blob + vec_offset + 2 * axis, static_cast<std::uint16_t>(static_cast<int>(counts) + psmove::kZcm1ZeroOffset));
}

}  // namespace

bool PsMoveZcm1CalibrationEncodeJob::Validate() const noexcept {
  for (const auto& b : blocks) {
    if (b.size() < kPsMoveCalibrationBlockSize) return false;
  }
  for (std::size_t i = 0; i < 3; ++i) {
    if (!std::isfinite(calibration.accel_scale[i]) || !(calibration.accel_scale[i] > 0.0f)) return false;
    if (!std::isfinite(calibration.gyro_scale[i]) || calibration.gyro_scale[i] == 0.0f) return false;
    if (!std::isfinite(calibration.accel_bias[i]) || calibration.gyro_bias[i] != 0.0f) return false;
  }
  const Zcm1Readings r = zcm1_readings(calibration);
  for (std::size_t i = 0; i < 3; ++i) {
    if (!fits(r.accel_max[i]) || !fits(r.accel_min[i]) || !fits(r.gyro_80rpm[i])) return false;
    if (r.accel_max[i] <= r.accel_min[i]) return false;
  }
  return true;
}

bool PsMoveZcm1CalibrationEncodeJob::Run() const noexcept {
  if (!Validate()) return false;
  // Build the 143-byte blob (layout: psmove_calibration.hpp), then cut it into blocks.
  std::array<std::uint8_t, kPsMoveZcm1BlobSize> blob{};
  // Every u16 field (4..105) starts at "0" = 0x8000, so the gyro biases read as zero.
  for (std::size_t at = 4; at < 106; at += 2) detail::put_le_u16(blob.data() + at, psmove::kZcm1ZeroOffset);
  const Zcm1Readings r = zcm1_readings(calibration);
  constexpr std::array<std::size_t, 3> kMax{22, 28, 4};
  constexpr std::array<std::size_t, 3> kMin{10, 34, 16};
  constexpr std::array<std::size_t, 3> kRot{70, 78, 86};
  for (std::size_t axis = 0; axis < 3; ++axis) {
    // Each +-1 g vector reads gravity on its own axis and the bias on the other two.
    for (std::size_t other = 0; other < 3; ++other) {
      const double bias = std::nearbyint(calibration.accel_bias[other]);
      put_axis(blob.data(), kMax[axis], other, other == axis ? r.accel_max[axis] : bias);
      put_axis(blob.data(), kMin[axis], other, other == axis ? r.accel_min[axis] : bias);
      put_axis(blob.data(), kRot[axis], other, other == axis ? r.gyro_80rpm[axis] : 0.0);
    }
    const std::uint32_t one = std::bit_cast<std::uint32_t>(1.0f);
    for (std::size_t k = 0; k < 4; ++k) blob[106 + 4 * axis + k] = static_cast<std::uint8_t>(one >> (8 * k));
  }
  constexpr std::array<std::uint8_t, 3> kTags{0x00, 0x01, 0x82};
  for (std::size_t i = 0; i < 3; ++i) {
    std::uint8_t* b = blocks[i].data();
    if (i == 0) {
      std::memcpy(b, blob.data(), kPsMoveCalibrationBlockSize);
    } else {
      std::memcpy(b + 2, blob.data() + kPsMoveCalibrationBlockSize + (i - 1) * (kPsMoveCalibrationBlockSize - 2),
                  kPsMoveCalibrationBlockSize - 2);
    }
    b[0] = kPsMoveCalibrationId;
    b[1] = kTags[i];
  }
  return true;
}

}  // namespace proprio::drivers::sony
