// Madgwick's gradient-descent MARG filter (S. Madgwick, "An efficient orientation filter for
// inertial and inertial/magnetic sensor arrays", 2010), written from the paper's equations.
// Baseline only (tests and benches). Earth frame ENU; sensor -> ENU quaternion.
//
// Note on the widely copied x-io C code: its reference field components bx/bz come out a
// factor of 2 too large (dlaidig/broad#1, arduino-libraries/MadgwickAHRS#50), which biases
// the magnetic cost. Here the reference field is the rotated measurement's own horizontal
// norm and vertical part, without that factor.
#pragma once

#include <glm/gtc/quaternion.hpp>

#include "proprio/drivers/imu_sample.hpp"

namespace proprio::fusion {

struct MadgwickParams {
  float beta = 0.12f;  // gradient step gain, rad/s (BROAD's best single beta)
};

class Madgwick {
 public:
  explicit Madgwick(const MadgwickParams& params = {}) noexcept : p_(params) {}

  // First sample initialises from accelerometer (+ magnetometer); later ones integrate.
  bool update(const drivers::ImuSample& sample, bool use_mag = true) noexcept;
  [[nodiscard]] glm::quat quat() const noexcept { return q_; }

 private:
  MadgwickParams p_;
  glm::quat q_{1.0f, 0.0f, 0.0f, 0.0f};
  std::int64_t last_t_ns_ = 0;
  bool started_ = false;
};

// Sensor -> ENU orientation from one accelerometer (+ magnetometer) reading (TRIAD).
// Without a usable magnetometer the heading is chosen so that sensor x stays east-ish.
[[nodiscard]] glm::quat quat_from_acc_mag(const glm::vec3& acc, const glm::vec3& mag,
                                          bool use_mag) noexcept;

}  // namespace proprio::fusion
