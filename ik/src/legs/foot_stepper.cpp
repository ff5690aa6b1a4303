#include "proprio/ik/foot_stepper.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "proprio/ik/bone_frames.hpp"

namespace proprio::ik {
namespace {
glm::vec3 Flat(const glm::vec3& v) noexcept { return {v.x, 0.0f, v.z}; }
// A clock's step period: the mean of the last estimate and this interval, when the interval
// is a plausible step (shared by the head-bob and the arm-swing clocks).
void UpdatePeriod(float& period_s, float since_s, const StepperParams& p) noexcept {
  if (since_s > p.min_step_period_s && since_s < p.max_step_period_s) {
    period_s = period_s > 0.0f ? 0.5f * (period_s + since_s) : since_s;
  }
}
// A swing still under way finishes within `within_s` (it still lands on its spot: no slide).
void LandWithin(FootState& foot, float within_s) noexcept {
  const float left = 1.0f - foot.phase;
  if (left * foot.swing_s > within_s) foot.swing_s = within_s / std::max(left, 1e-3f);
}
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
  // A walker's feet land closer to the line of travel than a stander's (step width).
  const float half_width_m = clocked_ ? p_.walk_half_width_m : p_.stance_half_width_m;
  glm::vec3 spot = Flat(in.balance_m) + right * (side * half_width_m * in.scale) -
                   fwd * (p_.ankle_behind_m * in.scale) +
                   Flat(velocity_mps_) * (clocked_ ? std::max(p_.lead_time_s, p_.walk_lead_share_of_period * clock_period_s_)
                                                     : p_.lead_time_s);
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
  travel_slow_mps_ = glm::vec3(0.0f);
  last_t_ns_ = in.t_ns;
  head_samples_ = 0;
  last_min_t_ns_ = 0;
  step_period_s_ = 0.0f;
  clock_period_s_ = 0.0f;
  arm_samples_ = 0;
  arm_last_sign_ = 0;
  arm_last_t_ns_ = 0;
  arm_period_s_ = 0.0f;
  fast_walk_s_ = 0.0f;
  pending_lift_ = false;
  pending_pick_ = -1;
  initialised_ = true;
}

bool FootStepper::DetectBobMinimum(const StepperInput& in) noexcept {
  if (!p_.bob_timing || in.head_height_m <= 0.0f) {
    head_samples_ = 0;
    return false;
  }
  const float dt_s = head_samples_ > 0 && in.t_ns > last_t_ns_
                         ? std::min(static_cast<float>(in.t_ns - last_t_ns_) * 1e-9f, 0.1f)
                         : 0.0f;
  head_smooth_m_ = head_samples_ == 0 ? in.head_height_m
                                      : head_smooth_m_ + (dt_s / (p_.bob_smoothing_s + dt_s)) * (in.head_height_m - head_smooth_m_);
  const float h = head_smooth_m_;
  bool minimum = false;
  if (head_samples_ >= 2 && head_prev_m_ < head_prev2_m_ && head_prev_m_ <= h &&
      head_peak_m_ - head_prev_m_ > p_.bob_min_dip_m * in.scale) {
    const float since_s = last_min_t_ns_ > 0 ? static_cast<float>(in.t_ns - last_min_t_ns_) * 1e-9f : 0.0f;
    if (last_min_t_ns_ == 0 || since_s > p_.min_step_period_s) {
      UpdatePeriod(step_period_s_, since_s, p_);
      last_min_t_ns_ = in.t_ns;
      head_peak_m_ = head_prev_m_;
      minimum = true;
    }
  }
  head_peak_m_ = std::max(head_peak_m_, h);
  if (head_samples_ == 0) head_peak_m_ = h;
  head_prev2_m_ = head_samples_ > 0 ? head_prev_m_ : h;
  head_prev_m_ = h;
  head_samples_ = std::min(head_samples_ + 1, 2);
  return minimum;
}

int FootStepper::DetectArmExtreme(const StepperInput& in, float dt_s) noexcept {
  const float speed = glm::length(velocity_mps_);
  if (!in.wrists_valid || speed < 0.1f * in.scale) {
    arm_samples_ = 0;
    arm_last_sign_ = 0;
    return 0;
  }
  const float a = glm::dot(Flat(in.wrist_m[1] - in.wrist_m[0]), velocity_mps_ / speed);
  arm_smooth_m_ = arm_samples_ == 0 ? a : arm_smooth_m_ + (dt_s / (p_.bob_smoothing_s + dt_s)) * (a - arm_smooth_m_);
  const float h = arm_smooth_m_;
  int sign = 0;
  if (arm_samples_ >= 2) {
    const float swing_m = p_.arm_min_swing_m * in.scale;
    if (arm_last_sign_ != 1 && arm_prev_m_ > arm_prev2_m_ && arm_prev_m_ >= h && arm_prev_m_ - arm_lo_m_ > swing_m) sign = 1;
    if (arm_last_sign_ != -1 && arm_prev_m_ < arm_prev2_m_ && arm_prev_m_ <= h && arm_hi_m_ - arm_prev_m_ > swing_m) sign = -1;
  }
  if (sign != 0) {
    const float since_s = arm_last_t_ns_ > 0 ? static_cast<float>(in.t_ns - arm_last_t_ns_) * 1e-9f : 0.0f;
    if (arm_last_t_ns_ > 0 && since_s < p_.min_step_period_s) {
      sign = 0;  // too soon after the last extreme: noise
    } else {
      UpdatePeriod(arm_period_s_, since_s, p_);
      arm_last_t_ns_ = in.t_ns;
      arm_last_sign_ = sign;
      arm_hi_m_ = arm_lo_m_ = arm_prev_m_;
    }
  }
  if (arm_samples_ == 0) arm_hi_m_ = arm_lo_m_ = h;
  arm_hi_m_ = std::max(arm_hi_m_, h);
  arm_lo_m_ = std::min(arm_lo_m_, h);
  arm_prev2_m_ = arm_samples_ > 0 ? arm_prev_m_ : h;
  arm_prev_m_ = h;
  arm_samples_ = std::min(arm_samples_ + 1, 2);
  return sign;
}

float FootStepper::ClockedSwing() const noexcept {
  return std::clamp(p_.swing_share_of_period * clock_period_s_, 0.2f, 1.5f * p_.swing_time_s);
}

void FootStepper::Lift(int f, float swing_s, bool walking) noexcept {
  auto& foot = feet_[static_cast<std::size_t>(f)];
  foot.planted = false;
  foot.phase = 0.0f;
  foot.swing_s = swing_s;
  foot.walking = walking;
  foot.from_m = foot.ankle_m;
  foot.from_yaw_rad = foot.yaw_rad;
  last_swung_ = f;
}

bool FootStepper::Run(const StepperInput& in, StepperOutput& out) noexcept {
  if (!Validate(in)) return false;
  if (!initialised_) Initialise(in);
  const float dt_s = in.t_ns > last_t_ns_
                         ? std::min(static_cast<float>(in.t_ns - last_t_ns_) * 1e-9f, 0.1f)
                         : 0.0f;
  const bool head_minimum = DetectBobMinimum(in);
  last_t_ns_ = in.t_ns;
  velocity_mps_ = Flat(in.velocity_mps);
  // The travel averaged over about a step: what is left of the velocity is the sway.
  travel_slow_mps_ += (dt_s / (p_.sway_average_s + dt_s)) * (velocity_mps_ - travel_slow_mps_);
  const float speed = glm::length(velocity_mps_);
  const bool walking = speed > p_.walk_speed_mps * in.scale;
  fast_walk_s_ = speed > p_.arm_clock_speed_mps * in.scale ? fast_walk_s_ + dt_s : 0.0f;
  const int arm_extreme = DetectArmExtreme(in, dt_s);
  // Walking with a measured bob: the head's minima time the steps.
  const bool head_timed = walking && step_period_s_ > 0.0f && last_min_t_ns_ > 0 &&
                          static_cast<float>(in.t_ns - last_min_t_ns_) * 1e-9f < p_.bob_memory_s;
  // Else, on a sustained fast walk, the arm swing's extremes do; until two extremes give
  // a period, the standing swing's (swing_time_s / swing_share_of_period) stands in, so a
  // walk already under way is timed from its first extreme.
  const bool arm_timed = !head_timed && walking && fast_walk_s_ >= p_.arm_clock_hold_s && arm_last_t_ns_ > 0 &&
                         static_cast<float>(in.t_ns - arm_last_t_ns_) * 1e-9f < p_.bob_memory_s;
  const bool clocked = head_timed || arm_timed;
  clocked_ = clocked;
  clock_period_s_ = head_timed ? step_period_s_ : arm_period_s_ > 0.0f ? arm_period_s_ : p_.swing_time_s / p_.swing_share_of_period;
  // The clock's tick: a double support (a head minimum, or an extreme of the arm swing).
  const bool double_support = head_timed ? head_minimum : arm_timed && arm_extreme != 0;
  const float max_heel_lift_m = clocked ? p_.walk_max_heel_lift_m : p_.max_heel_lift_m;

  // Advance a swinging foot; its landing spot keeps tracking where the body is going.
  bool any_swing = false;
  for (int f = 0; f < 2; ++f) {
    auto& foot = feet_[static_cast<std::size_t>(f)];
    if (foot.planted) continue;
    any_swing = true;
    foot.phase = std::min(1.0f, foot.phase + dt_s / std::max(foot.swing_s, 0.05f));
    const glm::vec3 to = Spot(f, in);
    const float ph = foot.phase;
    const float s = SmoothStep(ph);
    const float q = 1.0f - 2.0f * ph;
    const float progress = foot.walking && ph < 0.5f ? s + p_.walk_swing_launch * ph * q * q : s;
    foot.ankle_m = foot.from_m + (to - foot.from_m) * progress;
    // The swing starts at the height the foot left from (a raised heel), not on the floor.
    // The lift is sin^2, not sin: it leaves and meets the floor at zero vertical speed (sin
    // landed at pi x lift / swing, ~0.4 m/s, and stopped dead: a velocity step per landing).
    const float lift_share =
        p_.lift_full_distance_m > 0.0f
            ? std::clamp(glm::length(Flat(to - foot.from_m)) / (p_.lift_full_distance_m * in.scale), p_.lift_min_share, 1.0f)
            : 1.0f;
    foot.ankle_m.y = foot.from_m.y + (in.ankle_height_m - foot.from_m.y) * s +
                     lift_share * p_.lift_m * in.scale * std::sin(3.14159265f * ph) * std::sin(3.14159265f * ph);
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
      if (horiz < in.leg_length_m && y <= in.ankle_height_m + max_heel_lift_m * in.scale) {
        foot.ankle_m.y = y;
      } else {
        // Never both feet in the air while walking: a swing past half-way lands where it is
        // (it only drops, it never slides) so the trailing foot can go. Every walk, not only
        // a bob-timed one: a turn or a walker without a head bob had long stretches with
        // both feet off the floor (walk-turn-left: 25 % of its frames).
        auto& other = feet_[1 - f];
        const float other_xz = glm::length(Flat(in.hip_m[1 - f] - other.ankle_m));
        const float other_dy = in.hip_m[1 - f].y - in.ankle_height_m;
        const bool other_reachable = other_xz * other_xz + other_dy * other_dy < 0.97f * in.leg_length_m * in.leg_length_m;
        if (walking && !other.planted && other.phase > 0.5f && other_reachable) {
          other.planted = true;
          other.ankle_m.y = in.ankle_height_m;
        } else if (clocked && !other.planted && other.phase > p_.bob_land_phase) {
          // A clocked swing that cannot be set down where it is (out of reach) lands on its
          // spot within clock_rush_s (it never slides), so both feet are up only that long.
          LandWithin(other, p_.clock_rush_s);
        }
        Lift(static_cast<int>(f), clocked ? ClockedSwing() : p_.swing_time_s, walking);
        any_swing = true;
      }
    }
  }

  // A clocked walk: each tick (head minimum or arm extreme) is double support. A swing
  // still under way (past bob_land_phase) is the leading foot arriving late: it finishes
  // within bob_land_s (it still lands on its spot, so it never slides). The trailing planted foot (furthest
  // behind along the travel) then swings, for a share of the measured step period, as soon
  // as both feet are down, within bob_lift_window_s of the minimum.
  if (clocked && double_support) {
    pending_lift_ = true;
    pending_lift_t_ns_ = in.t_ns;
    // The arm's extreme names the trailing foot: the side of the forward wrist.
    pending_pick_ = head_timed ? -1 : (arm_extreme > 0 ? 1 : 0);
    for (auto& foot : feet_) {
      if (!foot.planted && foot.phase >= p_.bob_land_phase) LandWithin(foot, p_.bob_land_s);
    }
  }
  const bool lift_due = clocked && pending_lift_ &&
                        static_cast<float>(in.t_ns - pending_lift_t_ns_) * 1e-9f <= p_.bob_lift_window_s;
  if (!lift_due) pending_lift_ = false;
  // Only from double support: never both feet in the air.
  if (lift_due && feet_[0].planted && feet_[1].planted) {
    pending_lift_ = false;
    const glm::vec3 dir = velocity_mps_ / std::max(speed, 1e-4f);
    const float behind0 = -glm::dot(Flat(feet_[0].ankle_m - in.balance_m), dir);
    const float behind1 = -glm::dot(Flat(feet_[1].ankle_m - in.balance_m), dir);
    int pick = behind0 >= behind1 ? 0 : 1;
    // Which foot: the head sways over the stance foot, so in double support it is moving
    // towards the foot that takes the weight; the other one lifts.
    const glm::vec3 right{std::cos(in.heading_rad), 0.0f, -std::sin(in.heading_rad)};
    const float sway_mps = glm::dot(velocity_mps_ - travel_slow_mps_, right);
    if (std::fabs(sway_mps) > p_.sway_min_mps * in.scale) pick = sway_mps > 0.0f ? 0 : 1;
    if (pending_pick_ >= 0) pick = pending_pick_;
    Lift(pick, ClockedSwing(), walking);
    any_swing = true;
  }

  // Start a step: only from double support, the foot that is worst off first. While the
  // bob times a walk, only a turn or a lost balance (far outside the support) steps here.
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
      const bool want = clocked ? turn > p_.turn_threshold_rad
                                  : (off > threshold || turn > p_.turn_threshold_rad || outside_support);
      // While walking the feet alternate; otherwise the worse one goes.
      const float score = off / threshold + turn / p_.turn_threshold_rad +
                          (walking && f != last_swung_ ? 0.5f : 0.0f);
      if (want && score > worst) {
        worst = score;
        pick = f;
      }
    }
    if (pick >= 0) {
      Lift(pick, p_.swing_time_s, walking);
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
