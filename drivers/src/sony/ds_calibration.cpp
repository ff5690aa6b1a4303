#include "proprio/drivers/sony/ds_calibration.hpp"

#include <cstdlib>
#include <numbers>

#include "../le.hpp"
#include "proprio/drivers/sony/sony_crc.hpp"

namespace proprio::drivers::sony {

namespace {

constexpr float kStandardGravity = 9.80665f;
constexpr std::int32_t kS16Max = 32767;

}  // namespace

ParseError decode_ds_calibration_fields(std::span<const std::uint8_t> report, CalibrationReportKind kind,
                                        DsCalibrationFields& out) noexcept {
  const bool ds4_usb = kind == CalibrationReportKind::ds4_usb;
  const std::uint8_t id = ds4_usb ? kDs4CalibrationUsbId : kDs4CalibrationBtId;  // both 0x05 otherwise
  const std::size_t size = ds4_usb ? kDs4CalibrationUsbSize : kDs4CalibrationBtSize;
  if (report.empty()) return ParseError::too_short;
  if (report[0] != id) return ParseError::wrong_report_id;
  if (report.size() < size) return ParseError::too_short;
  if (report.size() > size) return ParseError::too_long;
  const bool has_crc = kind == CalibrationReportKind::ds4_bt || kind == CalibrationReportKind::dualsense_bt;
  if (has_crc && !crc32_matches(kCrcSeedFeature, report)) return ParseError::bad_crc;

  const std::uint8_t* p = report.data();
  auto at = [p](std::size_t offset) { return detail::le_i16(p + offset); };
  DsCalibrationFields f;
  for (std::size_t axis = 0; axis < 3; ++axis) f.gyro_bias[axis] = at(1 + 2 * axis);
  if (kind == CalibrationReportKind::ds4_bt) {
    for (std::size_t axis = 0; axis < 3; ++axis) {
      f.gyro_plus[axis] = at(7 + 2 * axis);
      f.gyro_minus[axis] = at(13 + 2 * axis);
    }
  } else {
    for (std::size_t axis = 0; axis < 3; ++axis) {
      f.gyro_plus[axis] = at(7 + 4 * axis);
      f.gyro_minus[axis] = at(9 + 4 * axis);
    }
  }
  f.gyro_speed_plus = at(19);
  f.gyro_speed_minus = at(21);
  for (std::size_t axis = 0; axis < 3; ++axis) {
    f.acc_plus[axis] = at(23 + 4 * axis);
    f.acc_minus[axis] = at(25 + 4 * axis);
  }
  out = f;
  return ParseError::none;
}

DsImuCalibration ds_fallback_calibration() noexcept {
  DsImuCalibration c;
  for (auto& a : c.accel) a = DsAxisCalibration{0, kDsAccelRange, kS16Max};
  for (auto& g : c.gyro) g = DsAxisCalibration{0, kDsGyroRange, kS16Max};
  return c;
}

DsImuCalibration ds_calibration_from_fields(const DsCalibrationFields& f) noexcept {
  const DsImuCalibration fallback = ds_fallback_calibration();
  DsImuCalibration c;
  // int arithmetic as in the kernel (the fields are promoted from s16 to int).
  const int speed_2x = f.gyro_speed_plus + f.gyro_speed_minus;
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const int bias = f.gyro_bias[axis];
    DsAxisCalibration& g = c.gyro[axis];
    g.bias = 0;  // forced to 0 since Linux 6.3: the pads report an unreliable bias
    g.numer = speed_2x * kDsGyroResPerDegS;
    g.denom = std::abs(f.gyro_plus[axis] - bias) + std::abs(f.gyro_minus[axis] - bias);
    if (g.denom == 0) g = fallback.gyro[axis];

    const int range_2g = f.acc_plus[axis] - f.acc_minus[axis];
    DsAxisCalibration& a = c.accel[axis];
    a.bias = static_cast<std::int16_t>(f.acc_plus[axis] - range_2g / 2);  // C division, as the kernel
    a.numer = 2 * kDsAccelResPerG;
    a.denom = range_2g;
    if (a.denom == 0) a = fallback.accel[axis];
  }
  return c;
}

std::int32_t ds_apply_kernel(const DsAxisCalibration& c, std::int16_t raw) noexcept {
  if (c.denom == 0) return 0;
  // mult_frac(n, x, d) = (x / d) * n + ((x % d) * n) / d, in 64 bits so it cannot overflow.
  const std::int64_t x = static_cast<std::int64_t>(raw) - c.bias;
  const std::int64_t q = x / c.denom;
  const std::int64_t r = x % c.denom;
  return static_cast<std::int32_t>(q * c.numer + (r * c.numer) / c.denom);
}

DsSiScale ds_si_scale(const DsImuCalibration& c) noexcept {
  DsSiScale s;
  constexpr double kDegToRad = std::numbers::pi / 180.0;
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const DsAxisCalibration& a = c.accel[axis];
    const DsAxisCalibration& g = c.gyro[axis];
    s.accel_bias[axis] = static_cast<float>(a.bias);
    s.gyro_bias[axis] = static_cast<float>(g.bias);
    s.accel_scale[axis] =
        a.denom == 0 ? 0.0f
                     : static_cast<float>(static_cast<double>(a.numer) / a.denom / kDsAccelResPerG * kStandardGravity);
    s.gyro_scale[axis] =
        g.denom == 0 ? 0.0f
                     : static_cast<float>(static_cast<double>(g.numer) / g.denom / kDsGyroResPerDegS * kDegToRad);
  }
  return s;
}

}  // namespace proprio::drivers::sony
