// Body proportions of a fake person from their height, so scenarios scale to any user.
// Ratios are the usual anthropometric fractions of stature H (Drillis & Contini style):
// eye height ~0.936 H, shoulder height ~0.818 H, hip (femur head) ~0.53 H, arm span ~H.
#pragma once

namespace proprio::drivers::fake {

struct BodyDims {
  float height_m = 1.75f;
  float eye_height_m = 0.936f * 1.75f;       // where an HMD sits
  float shoulder_height_m = 0.818f * 1.75f;
  float hip_height_m = 0.53f * 1.75f;        // pivot for leaning
  float shoulder_width_m = 0.259f * 1.75f;   // between the shoulder joints
  float arm_span_m = 1.75f;                  // fingertip to fingertip in a T-pose
  float hand_length_m = 0.108f * 1.75f;
  float eye_forward_m = 0.09f;               // eyes in front of the neck axis

  // Controller grip (palm) distance from the body mid-plane in a T-pose.
  [[nodiscard]] float tpose_hand_x_m() const noexcept { return 0.5f * arm_span_m - 0.5f * hand_length_m; }
  // Shoulder joint to palm, arm straight.
  [[nodiscard]] float arm_reach_m() const noexcept { return tpose_hand_x_m() - 0.5f * shoulder_width_m; }
};

// Non-positive or absurd heights (outside 0.5..2.5 m) fall back to the 1.75 m default.
[[nodiscard]] BodyDims body_dims_for_height(float height_m) noexcept;

}  // namespace proprio::drivers::fake
