// Feet on the floor: planted feet never slide; a step state machine (idle, step, walk)
// moves one foot at a time when the balance point leaves the support region, when the foot is
// far from where it belongs under the body, or when the body has turned past a threshold.
#pragma once

#include <array>
#include <cstdint>

#include <glm/vec3.hpp>

namespace proprio::ik {

enum class GaitState : std::uint8_t { idle = 0, step = 1, walk = 2 };

struct StepperParams {
  float stance_half_width_m = 0.10f;  // lateral ankle offset from the pelvis line
  float ankle_behind_m = 0.05f;       // ankle joints sit behind the balance point
  float step_threshold_m = 0.14f;     // foot this far from its spot -> step
  float walk_threshold_m = 0.05f;     // smaller threshold while walking (keep the rhythm)
  float support_radius_m = 0.16f;     // balance point this far from the feet centre -> step
  float turn_threshold_rad = 0.9f;    // foot yaw this far from the heading -> step (~50 deg)
  float swing_time_s = 0.45f;
  float lift_m = 0.06f;               // ankle lift at mid-swing
  float max_heel_lift_m = 0.07f;      // a planted foot out of reach may raise its ankle this much
  float walk_speed_mps = 0.35f;       // balance-point speed above which the gait is `walk`
  float lead_time_s = 0.20f;          // place the swing foot where the body is going
};

struct FootState {
  glm::vec3 ankle_m{0.0f};  // current ankle position (world)
  float yaw_rad = 0.0f;     // foot heading
  bool planted = true;
  // Swing bookkeeping (valid while !planted).
  glm::vec3 from_m{0.0f};
  float from_yaw_rad = 0.0f;
  float phase = 0.0f;       // 0..1
};

struct StepperInput {
  std::int64_t t_ns = 0;
  // Where the body's weight is over the floor: the pelvis of an upright body; while bent
  // (crouch, lean) the solver holds it over the feet so bending never walks the feet.
  glm::vec3 balance_m{0.0f};
  // Horizontal travel of the body (smoothed; zero while bent, where the feet stay put).
  glm::vec3 velocity_mps{0.0f};
  float heading_rad = 0.0f;  // pelvis heading
  float ankle_height_m = 0.08f;  // ankle joint above the floor when planted
  // Femur heads and leg length: a planted foot the leg cannot reach raises its heel, then
  // is lifted (a step) rather than dragged, so "planted" always means "not sliding".
  std::array<glm::vec3, 2> hip_m{};
  float leg_length_m = 0.0f;     // 0 = no reach check
  float scale = 1.0f;            // body height / 1.75 m: thresholds scale with the body
};

struct StepperOutput {
  std::array<glm::vec3, 2> ankle_m{};  // 0 = left, 1 = right
  std::array<float, 2> foot_yaw_rad{};
  std::array<bool, 2> planted{};
  GaitState gait = GaitState::idle;
  glm::vec3 support_centre_m{0.0f};  // balance point the feet support (floor, y = 0)
};

class FootStepper {
 public:
  explicit FootStepper(const StepperParams& params = {}) noexcept : p_(params) {}
  [[nodiscard]] bool Validate(const StepperInput& in) const noexcept;
  bool Run(const StepperInput& in, StepperOutput& out) noexcept;  // false: output untouched
  void Reset() noexcept { initialised_ = false; }
  [[nodiscard]] const std::array<FootState, 2>& feet() const noexcept { return feet_; }
  // The point the current feet support (floor), i.e. where an upright pelvis would stand.
  [[nodiscard]] glm::vec3 SupportCentre(float heading_rad, float scale) const noexcept;
  [[nodiscard]] bool initialised() const noexcept { return initialised_; }

 private:
  [[nodiscard]] glm::vec3 Spot(int foot, const StepperInput& in) const noexcept;
  void Initialise(const StepperInput& in) noexcept;

  StepperParams p_;
  std::array<FootState, 2> feet_{};
  glm::vec3 velocity_mps_{0.0f};
  std::int64_t last_t_ns_ = 0;
  int last_swung_ = 1;
  bool initialised_ = false;
};

}  // namespace proprio::ik
