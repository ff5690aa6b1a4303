// Synthetic IMU: exact samples for a known orientation trajectory, so tests compare the
// filter against a truth. ENU earth frame; lab field 44 uT with 69 degrees dip (BROAD's lab).
#pragma once

#include <cmath>
#include <cstdint>

#include <glm/gtc/quaternion.hpp>

#include "proprio/drivers/imu_sample.hpp"

namespace proprio::fusion::test {

inline constexpr float kG = 9.81f;
inline const glm::vec3 kFieldEnu_uT{0.0f, 44.0f * 0.3584f, -44.0f * 0.9336f};  // dip 69 deg

// Sample at t for sensor -> ENU orientation q, body rate w, extra linear acceleration in ENU.
inline drivers::ImuSample make_sample(std::int64_t t_ns, const glm::quat& q, const glm::vec3& w,
                                      const glm::vec3& lin_acc_enu = glm::vec3(0.0f),
                                      const glm::vec3& field_enu = kFieldEnu_uT) {
  drivers::ImuSample s;
  s.t_ns = t_ns;
  const glm::quat qi = glm::conjugate(q);
  s.acc_mps2 = qi * (glm::vec3(0.0f, 0.0f, kG) + lin_acc_enu);
  s.gyr_radps = w;
  s.mag_uT = qi * field_enu;
  s.has_mag = true;
  return s;
}

// A non-finite estimate is infinitely wrong: fmin/fmax would otherwise turn NaN into 0 deg
// (and a worst-of loop would skip it), so a filter that outputs NaN would pass every check.
inline bool finite_quat(const glm::quat& q) {
  return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
}

// Angle of the rotation between two orientations, degrees.
inline float angle_deg(const glm::quat& a, const glm::quat& b) {
  const glm::quat e = glm::normalize(a * glm::conjugate(b));
  if (!finite_quat(e)) return INFINITY;
  return 2.0f * std::acos(std::fmin(1.0f, std::fabs(e.w))) * 57.2957795f;
}

// Tilt-only part of the error (heading removed), degrees: BROAD's inclination.
inline float inclination_deg(const glm::quat& est, const glm::quat& truth) {
  const glm::quat e = glm::normalize(est * glm::conjugate(truth));
  if (!finite_quat(e)) return INFINITY;
  return 2.0f * std::acos(std::fmin(1.0f, std::sqrt(e.w * e.w + e.z * e.z))) * 57.2957795f;
}

// Heading-only part of the error, degrees.
inline float heading_deg(const glm::quat& est, const glm::quat& truth) {
  const glm::quat e = glm::normalize(est * glm::conjugate(truth));
  if (!finite_quat(e)) return INFINITY;
  return 2.0f * std::atan2(std::fabs(e.z), std::fabs(e.w)) * 57.2957795f;
}

}  // namespace proprio::fusion::test
