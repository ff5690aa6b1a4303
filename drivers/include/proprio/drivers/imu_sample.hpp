// One inertial sample as every parser emits it: SI units in the device's *sensor* frame
// (the chip's axes; the IMU-to-device pose is applied later, in fusion), time on the
// device's own clock unwrapped to 64-bit nanoseconds.
#pragma once

#include <cstdint>

#include <glm/vec3.hpp>

namespace proprio::drivers {

struct ImuSample {
  std::int64_t t_ns = 0;      // device tick counter, unwrapped, converted to ns
  std::uint64_t seq = 0;      // device sequence number, unwrapped (0 when the device has none)
  glm::vec3 acc_mps2{0.0f};   // specific force (linear acceleration minus gravity), m/s^2
  glm::vec3 gyr_radps{0.0f};  // angular rate, rad/s
  glm::vec3 mag_uT{0.0f};     // magnetic field, microtesla; valid only when has_mag
  bool has_mag = false;
};

}  // namespace proprio::drivers
