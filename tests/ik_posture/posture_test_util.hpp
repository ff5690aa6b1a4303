// Helpers for the posture tests: body-frame inputs at a fixed rate.
#pragma once

#include <cstdint>

#include <glm/gtc/quaternion.hpp>

#include "proprio/ik/posture/classifier.hpp"

namespace posture_test {

inline constexpr float kH = 1.6f;
inline constexpr std::int64_t kDtNs = 16'666'667;  // 60 Hz

// Head looking along the body heading (+x), pitched by pitch_rad (down < 0).
inline glm::quat HeadLooking(float pitch_rad) {
  const glm::quat along_x = glm::angleAxis(-1.5707963f, glm::vec3(0, 1, 0));
  return along_x * glm::angleAxis(pitch_rad, glm::vec3(1, 0, 0));
}

inline proprio::ik::PostureInput Input(std::int64_t frame, glm::vec3 head_m, float pitch_rad = 0.0f) {
  proprio::ik::PostureInput in;
  in.t_ns = frame * kDtNs;
  in.head_body_m = head_m;
  in.head_orientation_body = HeadLooking(pitch_rad);
  in.standing_head_height_m = kH;
  return in;
}

}  // namespace posture_test
