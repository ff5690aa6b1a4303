#include "proprio/drivers/fake/body_dims.hpp"

#include "proprio/drivers/fake/motion_source.hpp"

namespace proprio::drivers::fake {

BodyDims body_dims_for_height(float height_m) noexcept {
  const float h = (height_m >= 0.5f && height_m <= 2.5f) ? height_m : 1.75f;
  BodyDims d;
  d.height_m = h;
  d.eye_height_m = 0.936f * h;
  d.shoulder_height_m = 0.818f * h;
  d.hip_height_m = 0.53f * h;
  d.shoulder_width_m = 0.259f * h;
  d.arm_span_m = h;
  d.hand_length_m = 0.108f * h;
  d.eye_forward_m = 0.09f * h / 1.75f;
  return d;
}

std::string_view to_string(Posture p) noexcept {
  switch (p) {
    case Posture::unknown: return "unknown";
    case Posture::stand: return "stand";
    case Posture::crouch: return "crouch";
    case Posture::lean: return "lean";
    case Posture::step: return "step";
  }
  return "unknown";
}

}  // namespace proprio::drivers::fake
