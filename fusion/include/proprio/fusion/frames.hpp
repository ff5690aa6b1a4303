// Frame conventions at the edge of fusion. The filters work in ENU (x east, y north, z up),
// the frame of the magnetometer and of BROAD; the daemon's world is +Y up, -Z forward, with
// "forward" = magnetic north (or the 6D filter's arbitrary heading). Device frames follow the
// world convention too: +Y up, -Z forward, +X right, as OpenXR.
#pragma once

#include <glm/gtc/quaternion.hpp>

namespace proprio::fusion {

// q_world_enu: ENU coordinates -> world coordinates. East -> +X, north -> -Z, up -> +Y
// (a -90 degree rotation about x).
inline const glm::quat kQ_world_enu{0.70710678f, -0.70710678f, 0.0f, 0.0f};

// Where the IMU chip sits inside a device, from the device configuration: q_device_sensor
// maps sensor-frame vectors into the device frame (the position offset matters only for
// lever-arm effects and is kept for the arm/neck models).
struct ImuMount {
  glm::quat q_device_sensor{1.0f, 0.0f, 0.0f, 0.0f};
};

// Device orientation in the world from the filter's sensor -> ENU estimate:
// q_world_device = q_world_enu * q_enu_sensor * q_sensor_device.
[[nodiscard]] inline glm::quat world_from_sensor_enu(const glm::quat& q_enu_sensor,
                                                     const ImuMount& mount) noexcept {
  return glm::normalize(kQ_world_enu * q_enu_sensor * glm::conjugate(mount.q_device_sensor));
}

}  // namespace proprio::fusion
