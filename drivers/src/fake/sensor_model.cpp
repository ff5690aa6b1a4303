#include <cmath>

#include "proprio/drivers/fake/sensor_model.hpp"

#include <glm/gtc/quaternion.hpp>

namespace proprio::drivers::fake {

namespace {

constexpr float kDegToRad = 0.017453292519943295f;

// The chip's pose from Valve-style config vectors: where its +X and +Z point in the
// device frame, and its origin (devices.md: config imu.plus_x / plus_z / position).
Pose imu_pose(glm::vec3 plus_x, glm::vec3 plus_z, glm::vec3 position_m) {
  const glm::vec3 z = glm::normalize(plus_z);
  const glm::vec3 y = glm::normalize(glm::cross(z, plus_x));
  const glm::vec3 x = glm::cross(y, z);
  return {position_m, glm::normalize(glm::quat_cast(glm::mat3(x, y, z)))};
}

AxisSensor accel(float range_g, float sigma_mps2, glm::vec3 bias) {
  AxisSensor s;
  s.lsb = range_g * kGravity_mps2 / 32768.0f;
  s.noise_sigma = sigma_mps2;
  s.bias = bias;
  return s;
}

AxisSensor gyro(float range_dps, float sigma_radps, glm::vec3 bias) {
  AxisSensor s;
  s.lsb = range_dps * kDegToRad / 32768.0f;
  s.noise_sigma = sigma_radps;
  s.bias = bias;
  return s;
}

}  // namespace

glm::vec3 EarthField::world_uT(const glm::vec3& p_world_m) const noexcept {
  glm::vec3 b = strength_uT * glm::vec3{0.0f, -std::sin(dip_rad), -std::cos(dip_rad)} + disturbance_uT;
  if (glm::length(magnet_moment_uT_m3) > 0.0f) {
    glm::vec3 r = p_world_m - magnet_position_m;
    float d = glm::length(r);
    if (d < 0.05f) {
      r = d > 1e-6f ? r * (0.05f / d) : glm::vec3{0.0f, 0.05f, 0.0f};
      d = 0.05f;
    }
    const glm::vec3 u = r / d;
    b += (3.0f * glm::dot(magnet_moment_uT_m3, u) * u - magnet_moment_uT_m3) / (d * d * d);
  }
  return b;
}

ImuModel index_hmd_model() noexcept {
  ImuModel m;
  m.rate_hz = 1000.0f;  // 48 000 ticks at 48 MHz (captures)
  m.acc = accel(4.0f, 0.03f, {0.05f, -0.07f, 0.04f});
  m.gyr = gyro(2000.0f, 0.0017f, {-0.015f, -0.004f, 0.027f});
  // Mounting as in a real Index HMD config (index-hmd-28de-2300-config.json).
  m.T_device_imu = imu_pose({0.0f, -1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}, {-0.05334f, 0.03702f, 0.05707f});
  return m;
}

ImuModel index_controller_model() noexcept {
  ImuModel m;
  m.rate_hz = 48.0e6f / 192773.0f;  // ~249 Hz, 192 773 ticks apart (captures)
  m.acc = accel(8.0f, 0.04f, {-0.057f, -0.19f, 0.01f});
  m.gyr = gyro(2000.0f, 0.0017f, {0.006f, -0.011f, 0.017f});
  // Mounting as in a real wired Index controller config (tilted chip).
  m.T_device_imu = imu_pose({-0.17016f, -0.76451f, 0.62174f}, {0.98356f, -0.09310f, 0.15471f},
                            {-0.009305f, -0.058168f, 0.093743f});
  return m;
}

}  // namespace proprio::drivers::fake
