#include "proprio/ik/pelvis_heading.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "proprio/ik/bone_frames.hpp"

namespace proprio::ik {
namespace {
bool Finite(const glm::vec3& v) noexcept { return std::isfinite(v.x + v.y + v.z); }
glm::vec3 Flat(const glm::vec3& v) noexcept { return {v.x, 0.0f, v.z}; }
glm::vec3 Forward(float yaw) noexcept { return {-std::sin(yaw), 0.0f, -std::cos(yaw)}; }
}  // namespace

bool PelvisHeadingFilter::Validate(const HeadingInput& in) const noexcept {
  return Finite(in.gaze) && Finite(in.head_m) && Finite(in.pelvis_m) &&
         (!in.left_valid || Finite(in.left_hand_m)) && (!in.right_valid || Finite(in.right_hand_m));
}

void PelvisHeadingFilter::Reset(float heading_rad) noexcept {
  heading_rad_ = WrapPi(heading_rad);
  anchor_rad_ = heading_rad_;
  smooth_rad_ = heading_rad_;
  turning_ = false;
  has_state_ = true;
  last_t_ns_ = 0;
}

float PelvisHeadingFilter::Estimate(const HeadingInput& in, float current_rad) const noexcept {
  const glm::vec3 fwd = Forward(current_rad);
  glm::vec3 e = SafeNormalize(Flat(in.gaze), fwd);
  // Standing: only a share of the gaze's turn away from the anchor reaches the hips.
  const float walk = std::clamp((in.travel_speed_mps - p_.walk_share_from_mps) /
                                    std::max(p_.walk_share_full_mps - p_.walk_share_from_mps, 1e-3f),
                                0.0f, 1.0f);
  const float share = p_.gaze_share + (1.0f - p_.gaze_share) * walk;
  if (share < 1.0f) {
    const float gaze_yaw = std::atan2(-e.x, -e.z);
    e = Forward(anchor_rad_ + share * WrapPi(gaze_yaw - anchor_rad_));
  }
  const auto add_hand = [&](const glm::vec3& hand) {
    // Weight falls to 0 as the hand comes back to (and behind) the pelvis.
    const float ahead_m = glm::dot(Flat(hand - in.pelvis_m), fwd);
    const float w = p_.hand_weight * std::clamp(ahead_m / p_.hand_full_weight_m, 0.0f, 1.0f);
    e += w * SafeNormalize(Flat(hand - in.head_m), glm::vec3(0.0f));
  };
  if (in.left_valid) add_hand(in.left_hand_m);
  if (in.right_valid) add_hand(in.right_hand_m);
  if (std::fabs(e.x) + std::fabs(e.z) < 1e-6f) return current_rad;
  return std::atan2(-e.x, -e.z);
}

bool PelvisHeadingFilter::Run(const HeadingInput& in, HeadingOutput& out) noexcept {
  if (!Validate(in)) return false;
  if (!has_state_) {
    Reset(std::atan2(-in.gaze.x, -in.gaze.z));
    last_t_ns_ = in.t_ns;
  }
  const float dt_s = last_t_ns_ != 0 && in.t_ns > last_t_ns_
                         ? std::min(static_cast<float>(in.t_ns - last_t_ns_) * 1e-9f, 0.1f)
                         : 0.0f;
  last_t_ns_ = in.t_ns;
  const float est = Estimate(in, heading_rad_);
  const float diff = WrapPi(est - heading_rad_);
  if (!turning_ && std::fabs(diff) > p_.turn_threshold_rad) turning_ = true;
  if (turning_) {
    const float step = std::min(std::fabs(diff), p_.turn_rate_radps * dt_s);
    heading_rad_ = WrapPi(heading_rad_ + std::copysign(step, diff));
    if (std::fabs(WrapPi(est - heading_rad_)) < p_.settle_rad) turning_ = false;
  }
  // The anchor is the gaze's yaw low-passed: a look held long enough becomes the heading.
  const glm::vec3 g = Flat(in.gaze);
  if (std::fabs(g.x) + std::fabs(g.z) > 1e-6f) {
    const float gaze_yaw = std::atan2(-g.x, -g.z);
    const float a = p_.anchor_time_s > 0.0f ? dt_s / (p_.anchor_time_s + dt_s) : 1.0f;
    anchor_rad_ = WrapPi(anchor_rad_ + a * WrapPi(gaze_yaw - anchor_rad_));
  }
  // The published heading eases after the internal one, so a turn's start and end do not
  // jerk the pelvis (a velocity step becomes a ramp).
  const float a = p_.output_smoothing_s > 0.0f ? dt_s / (p_.output_smoothing_s + dt_s) : 1.0f;
  smooth_rad_ = WrapPi(smooth_rad_ + a * WrapPi(heading_rad_ - smooth_rad_));
  out.heading_rad = smooth_rad_;
  out.estimate_rad = est;
  out.turning = turning_;
  return true;
}

}  // namespace proprio::ik
