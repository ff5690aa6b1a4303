#include "proprio/drivers/sony/psmove_encoder.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "le.hpp"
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
    sony_detail::put_le_u16(p + 2 * i, to_counts(si[axis], scale[i], bias[i]));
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

}  // namespace proprio::drivers::sony
