// Pelvis heading as the paper gives it: estimate = gaze + w_L (head -> left hand)
// + w_R (head -> right hand), all horizontal; each hand's weight falls as the hand nears
// the pelvis and is 0 once it is behind it. The body turns only when the estimate is more
// than `turn_threshold_rad` (15 deg) off the current heading, then interpolates to it.
#pragma once

#include <cstdint>

#include <glm/vec3.hpp>

namespace proprio::ik {

struct HeadingParams {
  float turn_threshold_rad = 0.2618f;  // 15 deg
  float settle_rad = 0.035f;           // a turn ends once within 2 deg of the estimate
  float turn_rate_radps = 4.0f;        // interpolation speed while turning
  // Weight of a hand far in front of the pelvis. The paper's term; 0 by default because on
  // the 13 shared clips a hand reaching aside does not turn the hips (0.5: 7.76 cm MPJPE,
  // 0.1: 7.64, 0: 7.54). The hands still turn the chest (BodySolverConfig::chest_twist_share).
  float hand_weight = 0.0f;
  float hand_full_weight_m = 0.45f;    // forward distance (from the pelvis) of full weight
  // The gaze term is the gaze's yaw pulled towards a slow "anchor" (the gaze's yaw
  // low-passed over anchor_time_s): a standing user's hips follow only part of a look to
  // the side (mocap: hips turn ~0.3-0.4x of it), a look held for long becomes the heading,
  // and a walking user faces where the head goes. gaze_share = 1 is the paper's plain gaze.
  float gaze_share = 0.45f;            // of the gaze's yaw off the anchor, while standing
  float anchor_time_s = 8.0f;          // how slowly the anchor follows the heading
  float walk_share_from_mps = 0.3f;    // travel speed where the share starts rising to 1
  float walk_share_full_mps = 0.6f;    // travel speed of the full (paper) gaze share
  float output_smoothing_s = 0.1f;     // easing of the published heading (0 = none)
};

struct HeadingInput {
  std::int64_t t_ns = 0;
  glm::vec3 gaze{0.0f, 0.0f, -1.0f};  // head forward (world), any length
  glm::vec3 head_m{0.0f};
  glm::vec3 pelvis_m{0.0f};
  glm::vec3 left_hand_m{0.0f};
  glm::vec3 right_hand_m{0.0f};
  bool left_valid = false;
  bool right_valid = false;
  float travel_speed_mps = 0.0f;  // the body's smoothed horizontal speed (0 = standing)
};

struct HeadingOutput {
  float heading_rad = 0.0f;   // yaw about +Y, 0 = facing -Z
  float estimate_rad = 0.0f;  // the raw paper estimate this frame
  bool turning = false;
};

class PelvisHeadingFilter {
 public:
  explicit PelvisHeadingFilter(const HeadingParams& params = {}) noexcept : p_(params) {}
  [[nodiscard]] bool Validate(const HeadingInput& in) const noexcept;
  bool Run(const HeadingInput& in, HeadingOutput& out) noexcept;  // false: output untouched
  void Reset(float heading_rad) noexcept;
  // The raw estimate for a given current heading (exposed for tests and docs).
  [[nodiscard]] float Estimate(const HeadingInput& in, float current_rad) const noexcept;

 private:
  HeadingParams p_;
  float heading_rad_ = 0.0f;
  float anchor_rad_ = 0.0f;  // slow follower of the gaze's yaw (see gaze_share)
  float smooth_rad_ = 0.0f;  // the published, eased heading
  std::int64_t last_t_ns_ = 0;
  bool turning_ = false;
  bool has_state_ = false;
};

}  // namespace proprio::ik
