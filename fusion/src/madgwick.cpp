// Madgwick baseline. The gradient of 0.5|R(q)^T v - s|^2 is derived in closed form for a
// generic reference v, so gravity and the magnetic field share one function.
#include "proprio/fusion/madgwick.hpp"

#include <cmath>

#include "proprio/fusion/fast_math.hpp"

namespace proprio::fusion {
namespace {

// Gradient with respect to (w, x, y, z) of 0.5 |u - s|^2 with u = R(q)^T v, the reference
// v expressed in the sensor frame. With r = (x, y, z):
//   u = v - 2w (r x v) + 2 r x (r x v)
//   d/dw = -2 (r x v) . f
//   d/dr = 2w (f x v) + 2 ((r.v) f + v (r.f) - 2 r (v.f)),  f = u - s.
glm::vec4 cost_gradient(const glm::quat& q, const glm::vec3& v, const glm::vec3& s) {
  const glm::vec3 r(q.x, q.y, q.z);
  const glm::vec3 rxv = glm::cross(r, v);
  const glm::vec3 u = v - 2.0f * q.w * rxv + 2.0f * glm::cross(r, rxv);
  const glm::vec3 f = u - s;
  const float gw = -2.0f * glm::dot(rxv, f);
  const glm::vec3 gr = 2.0f * q.w * glm::cross(f, v) +
                       2.0f * (glm::dot(r, v) * f + v * glm::dot(r, f) - 2.0f * r * glm::dot(v, f));
  return {gw, gr.x, gr.y, gr.z};
}

}  // namespace

glm::quat quat_from_acc_mag(const glm::vec3& acc, const glm::vec3& mag, bool use_mag) noexcept {
  const float na = glm::length(acc);
  if (!(na > 1e-3f)) return {1.0f, 0.0f, 0.0f, 0.0f};
  const glm::vec3 up = acc / na;  // earth z in sensor coordinates
  glm::vec3 east = use_mag ? glm::cross(mag, up) : glm::vec3(0.0f);
  if (!(glm::length(east) > 1e-6f)) {
    // No field (or parallel to gravity): sensor x projected onto the horizontal is east.
    const glm::vec3 ref = std::fabs(up.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    east = ref - up * glm::dot(ref, up);
  }
  east = glm::normalize(east);
  const glm::vec3 north = glm::cross(up, east);
  // Rows of R_enu_sensor are east, north, up in sensor coordinates.
  const glm::mat3 r_sensor_enu(east, north, up);  // columns
  return normalized_or_identity(glm::quat_cast(glm::transpose(r_sensor_enu)));
}

bool Madgwick::update(const drivers::ImuSample& s, bool use_mag) noexcept {
  const bool mag_ok = use_mag && s.has_mag;
  if (!started_) {
    q_ = quat_from_acc_mag(s.acc_mps2, s.mag_uT, mag_ok);
    last_t_ns_ = s.t_ns;
    started_ = true;
    return true;
  }
  const std::int64_t dt_ns = s.t_ns - last_t_ns_;
  if (dt_ns <= 0) return false;
  last_t_ns_ = s.t_ns;
  const float dt = static_cast<float>(dt_ns) * 1e-9f;

  const glm::quat w(0.0f, s.gyr_radps.x, s.gyr_radps.y, s.gyr_radps.z);
  glm::quat dq = 0.5f * (q_ * w);
  const float na = glm::length(s.acc_mps2);
  if (na > 1e-3f) {
    glm::vec4 grad = cost_gradient(q_, glm::vec3(0.0f, 0.0f, 1.0f), s.acc_mps2 / na);
    const float nm = glm::length(s.mag_uT);
    if (mag_ok && nm > 1e-3f) {
      const glm::vec3 m = s.mag_uT / nm;
      const glm::vec3 h = q_ * m;  // measured field in ENU
      const glm::vec3 b(0.0f, std::sqrt(h.x * h.x + h.y * h.y), h.z);
      grad += cost_gradient(q_, b, m);
    }
    const float ng = glm::length(grad);
    if (ng > 1e-9f) {
      grad *= p_.beta / ng;
      dq = glm::quat(dq.w - grad.x, dq.x - grad.y, dq.y - grad.z, dq.z - grad.w);
    }
  }
  q_ = normalized_or_identity(glm::quat(q_.w + dq.w * dt, q_.x + dq.x * dt, q_.y + dq.y * dt,
                                        q_.z + dq.z * dt));
  return true;
}

}  // namespace proprio::fusion
