// Second-order low-pass as two cascaded first-order stages (critically damped). Unlike a
// fixed-coefficient Butterworth biquad it stays correct for irregular sample intervals: each
// stage's gain is recomputed from the actual dt only when dt changes, with no trig.
#pragma once

#include <glm/vec3.hpp>

namespace proprio::fusion {

// Gain of one first-order stage with time constant tau_s for a step of dt_s (exact
// discretisation would be 1 - exp(-dt/tau); dt/(tau+dt) matches it to second order).
[[nodiscard]] inline float lp_gain(float dt_s, float tau_s) noexcept {
  if (!(tau_s > 0.0f)) return 1.0f;
  return dt_s / (tau_s + dt_s);
}

struct LowPass2Vec3 {
  glm::vec3 stage1{0.0f};
  glm::vec3 stage2{0.0f};

  void reset(const glm::vec3& v) noexcept { stage1 = stage2 = v; }
  // gain from lp_gain(dt, tau / 2): the cascade then has a step response comparable to a
  // single stage of time constant tau.
  const glm::vec3& step(const glm::vec3& x, float gain) noexcept {
    stage1 += gain * (x - stage1);
    stage2 += gain * (stage1 - stage2);
    return stage2;
  }
};

}  // namespace proprio::fusion
