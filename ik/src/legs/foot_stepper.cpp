#include "proprio/ik/foot_stepper.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "proprio/ik/bone_frames.hpp"

namespace proprio::ik {
namespace {
glm::vec3 Flat(const glm::vec3& v) noexcept { return {v.x, 0.0f, v.z}; }
float SmoothStep(float s) noexcept { return s * s * (3.0f - 2.0f * s); }
}  // namespace

bool FootStepper::Validate(const StepperInput& in) const noexcept {
  return std::isfinite(in.balance_m.x + in.balance_m.y + in.balance_m.z + in.heading_rad) &&
         std::isfinite(in.velocity_mps.x + in.velocity_mps.y + in.velocity_mps.z) &&
         in.ankle_height_m >= 0.0f && in.scale > 0.1f && in.scale < 3.0f;
}

glm::vec3 FootStepper::Spot(int foot, const StepperInput& in) const noexcept {
  const float side = foot == 0 ? -1.0f : 1.0f;
  const glm::vec3 right{std::cos(in.heading_rad), 0.0f, -std::sin(in.heading_rad)};
  const glm::vec3 fwd{-std::sin(in.heading_rad), 0.0f, -std::cos(in.heading_rad)};
  glm::vec3 spot = Flat(in.balance_m) + right * (side * p_.stance_half_width_m * in.scale) -
                   fwd * (p_.ankle_behind_m * in.scale) +
                   Flat(velocity_mps_) * p_.lead_time_s;
  spot.y = in.ankle_height_m;
  return spot;
}

glm::vec3 FootStepper::SupportCentre(float heading_rad, float scale) const noexcept {
  const glm::vec3 fwd{-std::sin(heading_rad), 0.0f, -std::cos(heading_rad)};
  return Flat(0.5f * (feet_[0].ankle_m + feet_[1].ankle_m)) + fwd * (p_.ankle_behind_m * scale);
}

void FootStepper::Initialise(const StepperInput& in) noexcept {
  for (int f = 0; f < 2; ++f) {
    auto& foot = feet_[static_cast<std::size_t>(f)];
    foot = FootState{};
    foot.ankle_m = Spot(f, in);
    foot.yaw_rad = in.heading_rad;
  }
  velocity_mps_ = glm::vec3(0.0f);
  last_t_ns_ = in.t_ns;
  initialised_ = true;
}

bool FootStepper::Run(const StepperInput& in, StepperOutput& out) noexcept {
  if (!Validate(in)) return false;
  if (!initialised_) Initialise(in);
  const float dt_s = in.t_ns > last_t_ns_
                         ? std::min(static_cast<float>(in.t_ns - last_t_ns_) * 1e-9f, 0.1f)
                         : 0.0f;
  last_t_ns_ = in.t_ns;
  velocity_mps_ = Flat(in.velocity_mps);
  const float speed = glm::length(velocity_mps_);
  const bool walking = speed > p_.walk_speed_mps * in.scale;

  // Advance a swinging foot; its landing spot keeps tracking where the body is going.
  bool any_swing = false;
  for (int f = 0; f < 2; ++f) {
    auto& foot = feet_[static_cast<std::size_t>(f)];
    if (foot.planted) continue;
    any_swing = true;
    foot.phase = std::min(1.0f, foot.phase + dt_s / p_.swing_time_s);
    const glm::vec3 to = Spot(f, in);
    const float s = SmoothStep(foot.phase);
    foot.ankle_m = foot.from_m + (to - foot.from_m) * s;
    foot.ankle_m.y = in.ankle_height_m + p_.lift_m * in.scale * std::sin(3.14159265f * foot.phase);
    foot.yaw_rad = foot.from_yaw_rad + WrapPi(in.heading_rad - foot.from_yaw_rad) * s;
    if (foot.phase >= 1.0f) {
      foot.planted = true;
      foot.ankle_m.y = in.ankle_height_m;
    }
  }

  // A planted foot out of the leg's reach first lifts its heel (the ankle rises, the foot
  // does not slide); beyond `max_heel_lift_m` it is lifted off the floor: a step.
  if (in.leg_length_m > 0.0f) {
    for (std::size_t f = 0; f < 2; ++f) {
      auto& foot = feet_[f];
      if (!foot.planted) continue;
      const float horiz = glm::length(Flat(in.hip_m[f] - foot.ankle_m));
      float y = in.ankle_height_m;
      if (horiz < in.leg_length_m) {
        y = std::max(y, in.hip_m[f].y - std::sqrt(in.leg_length_m * in.leg_length_m - horiz * horiz));
      }
      if (horiz < in.leg_length_m && y <= in.ankle_height_m + p_.max_heel_lift_m * in.scale) {
        foot.ankle_m.y = y;
      } else {
        foot.planted = false;
        foot.phase = 0.0f;
        foot.from_m = foot.ankle_m;
        foot.from_yaw_rad = foot.yaw_rad;
        last_swung_ = static_cast<int>(f);
        any_swing = true;
      }
    }
  }

  // Start a step: only from double support, the foot that is worst off first.
  if (!any_swing) {
    const glm::vec3 mid = SupportCentre(in.heading_rad, in.scale);
    const bool outside_support =
        glm::length(Flat(in.balance_m) - Flat(mid)) > p_.support_radius_m * in.scale;
    const float threshold = (walking ? p_.walk_threshold_m : p_.step_threshold_m) * in.scale;
    int pick = -1;
    float worst = 0.0f;
    for (int f = 0; f < 2; ++f) {
      const auto& foot = feet_[static_cast<std::size_t>(f)];
      const float off = glm::length(Flat(foot.ankle_m - Spot(f, in)));
      const float turn = std::fabs(WrapPi(in.heading_rad - foot.yaw_rad));
      const bool want = off > threshold || turn > p_.turn_threshold_rad || outside_support;
      // While walking the feet alternate; otherwise the worse one goes.
      const float score = off / threshold + turn / p_.turn_threshold_rad +
                          (walking && f != last_swung_ ? 0.5f : 0.0f);
      if (want && score > worst) {
        worst = score;
        pick = f;
      }
    }
    if (pick >= 0) {
      auto& foot = feet_[static_cast<std::size_t>(pick)];
      foot.planted = false;
      foot.phase = 0.0f;
      foot.from_m = foot.ankle_m;
      foot.from_yaw_rad = foot.yaw_rad;
      last_swung_ = pick;
      any_swing = true;
    }
  }

  for (std::size_t f = 0; f < 2; ++f) {
    out.ankle_m[f] = feet_[f].ankle_m;
    out.foot_yaw_rad[f] = feet_[f].yaw_rad;
    out.planted[f] = feet_[f].planted;
  }
  out.gait = walking ? GaitState::walk : (any_swing ? GaitState::step : GaitState::idle);
  out.support_centre_m = SupportCentre(in.heading_rad, in.scale);
  return true;
}

}  // namespace proprio::ik
