// Rigid poses in proprio's world frame: right-handed, +Y up, -Z forward, metres.
// A Pose named T_a_b maps coordinates of frame b into frame a (so T_world_head is the
// head's pose in the world). Quaternions are glm::quat: constructed (w, x, y, z), stored
// x, y, z, w in memory (GLM 0.9.9 default), the same order as OpenXR and the shm ring.
#pragma once

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

namespace proprio {

struct Pose {
  glm::vec3 position_m{0.0f};
  glm::quat orientation{1.0f, 0.0f, 0.0f, 0.0f};  // w, x, y, z

  // Maps a point of the child frame into the parent frame.
  [[nodiscard]] glm::vec3 transform_point(const glm::vec3& p) const noexcept {
    return position_m + orientation * p;
  }
  // this * other: other expressed in this pose's frame, composed into the parent.
  [[nodiscard]] Pose operator*(const Pose& other) const noexcept {
    return Pose{transform_point(other.position_m), orientation * other.orientation};
  }
  [[nodiscard]] Pose inverse() const noexcept {
    const glm::quat qi = glm::conjugate(orientation);
    return Pose{qi * -position_m, qi};
  }
};

// Body-frame axes of the convention, for readability at call sites.
inline constexpr glm::vec3 kUp{0.0f, 1.0f, 0.0f};
inline constexpr glm::vec3 kForward{0.0f, 0.0f, -1.0f};
inline constexpr glm::vec3 kRight{1.0f, 0.0f, 0.0f};

}  // namespace proprio
