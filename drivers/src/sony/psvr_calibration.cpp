#include "proprio/drivers/sony/psvr_calibration.hpp"

#include <bit>
#include <cmath>
#include <cstring>

#include "../le.hpp"

namespace proprio::drivers::sony {

glm::vec3 PsvrCalibration::vec3_at(std::size_t offset) const noexcept {
  if (offset > blob.size() || blob.size() - offset < 12) return glm::vec3{0.0f};
  glm::vec3 v{0.0f};
  for (int i = 0; i < 3; ++i)
    v[i] = std::bit_cast<float>(detail::le_u32(blob.data() + offset + 4 * static_cast<std::size_t>(i)));
  return v;
}

glm::vec3 PsvrCalibration::accel_scale() const noexcept {
  const glm::vec3 range{accel_pos_x().x - accel_neg_x().x, accel_pos_y().y - accel_neg_y().y,
                        accel_pos_z().z - accel_neg_z().z};
  glm::vec3 s{1.0f};
  for (int i = 0; i < 3; ++i) {
    if (std::isfinite(range[i]) && range[i] > 0.1f) s[i] = 2.0f / range[i];  // else: identity
  }
  return s;
}

glm::vec3 PsvrCalibration::accel_offset() const noexcept {
  const glm::vec3 o{(accel_pos_x().x + accel_neg_x().x) * 0.5f, (accel_pos_y().y + accel_neg_y().y) * 0.5f,
                    (accel_pos_z().z + accel_neg_z().z) * 0.5f};
  glm::vec3 r{0.0f};
  for (int i = 0; i < 3; ++i) r[i] = std::isfinite(o[i]) ? o[i] : 0.0f;
  return r;
}

ParseError decode_psvr_calibration(std::span<const std::span<const std::uint8_t>> pages,
                                   PsvrCalibration& out) noexcept {
  PsvrCalibration c;
  unsigned have = 0;
  for (const std::span<const std::uint8_t> page : pages) {
    if (page.empty()) return ParseError::too_short;
    if (page[0] != kPsvrCalibrationId) return ParseError::wrong_report_id;
    if (page.size() < kPsvrCalibrationPageSize) return ParseError::too_short;
    if (page.size() > kPsvrCalibrationPageSize) return ParseError::too_long;
    const std::size_t index = page[1];
    if (page[2] != 0xAA || page[3] != 0x3C || index >= kPsvrCalibrationPages || (have & (1u << index)))
      return ParseError::bad_value;
    std::memcpy(c.blob.data() + index * kPsvrCalibrationPageData, page.data() + 6, kPsvrCalibrationPageData);
    have |= 1u << index;
  }
  if (have != (1u << kPsvrCalibrationPages) - 1u) return ParseError::not_calibrated;
  out = c;
  return ParseError::none;
}

}  // namespace proprio::drivers::sony
