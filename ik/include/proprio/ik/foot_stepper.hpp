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
  float walk_half_width_m = 0.06f;    // ... while the head bob times a walk (mocap walkers: 2-6 cm narrower)
  float ankle_behind_m = 0.05f;       // ankle joints sit behind the balance point
  float step_threshold_m = 0.14f;     // foot this far from its spot -> step
  float walk_threshold_m = 0.05f;     // smaller threshold while walking (keep the rhythm)
  float support_radius_m = 0.16f;     // balance point this far from the feet centre -> step
  float turn_threshold_rad = 0.9f;    // foot yaw this far from the heading -> step (~50 deg)
  float swing_time_s = 0.45f;
  float lift_m = 0.06f;               // ankle lift at mid-swing
  // A short step lifts less: the lift is lift_m x (distance to the landing spot /
  // lift_full_distance_m), at least lift_min_share of it. A 3 cm shuffle no longer goes
  // 6 cm up and down in 0.45 s (bow: the ankle's jitter 18x the actor's).
  float lift_full_distance_m = 0.30f;
  float lift_min_share = 0.2f;
  // A walking swing leaves the floor already moving: over its first half the progress along
  // the path is smoothstep(s) + launch x (s - smoothstep(s)) of the phase s, so it starts at
  // `launch` x its mean speed (< 3 keeps it moving forward); from half-way on it is the
  // smoothstep, where the no-flight rule may set it down, so no step decision changes. The
  // head-minimum lift comes ~2 frames after the actor's toe-off, whose foot is already
  // rolling forward: a smoothstep swing lagged it by 9-14 cm early on (walk_normal).
  float walk_swing_launch = 2.5f;
  // The launch term is launch x ph (1 - 2 ph)^2: same start speed, and it ends at half-way
  // with zero speed (the old launch x (ph - smoothstep) changed the foot's speed there in one
  // frame, from 0.25 to 1.5 x the mean: a kink in every walking swing).
  float max_heel_lift_m = 0.07f;      // a planted foot out of reach may raise its ankle this much
  float walk_speed_mps = 0.35f;       // balance-point speed above which the gait is `walk`
  float lead_time_s = 0.20f;          // place the swing foot where the body is going
  // Gait phase from the head's vertical bob: while walking the head is lowest in double
  // support, as the trailing foot leaves the floor (mocap: head minima within ~30 ms of
  // toe-off). Each minimum starts the trailing foot's swing; the swing lasts a share of
  // the measured step period. Without a clear bob the distance rules above time the steps.
  bool bob_timing = true;
  float bob_min_dip_m = 0.012f;       // a minimum counts when this far below the last peak
  float bob_smoothing_s = 0.04f;      // low-pass of the head height before looking for minima
  float bob_memory_s = 1.0f;          // bob timing holds this long after the last minimum
  float swing_share_of_period = 0.8f;
  float walk_lead_share_of_period = 0.5f;  // clocked walk: land this x period ahead (x speed)
  float walk_max_heel_lift_m = 0.10f;      // clocked walk: the trailing heel rises this much
  float sway_min_mps = 0.04f;  // lateral sway speed that tells which foot lifts (else the trailing one)
  float sway_average_s = 0.5f;  // the sway is the velocity minus its average over this long
  float min_step_period_s = 0.3f;     // minima closer than this are noise, not steps
  // At a head minimum (double support) a swing past this phase is late: it lands within
  // bob_land_s. The trailing foot lifts once both feet are down, within the window.
  float bob_land_phase = 0.3f;
  float bob_land_s = 0.06f;
  float bob_lift_window_s = 0.15f;
  float max_step_period_s = 1.0f;
  // Gait phase from the arm swing, for a sustained walk without a head bob (cmu_007_01's
  // head bobs +-3 mm): (right - left wrist) along the travel follows (left - right ankle)
  // (r = 0.99-1.00 there), so each extreme of it is a double support whose trailing foot
  // is on the side of the forward wrist. Only once the travel has stayed above
  // `arm_clock_speed_mps` for `arm_clock_hold_s`: a standing user's brief arm-moving
  // "walks" (0.38-0.40 m/s for a moment) keep the distance rules. The swings then follow
  // the bob clock's rules. It also times a walk's first steps, before the head bob has
  // given a period; until two arm extremes give one, swing_time_s / swing_share_of_period.
  float arm_clock_speed_mps = 0.6f;
  float arm_clock_hold_s = 0.2f;
  float arm_min_swing_m = 0.10f;  // an extreme counts this far past the last opposite one
  // A clocked walk (head or arm): when the stance foot runs out of reach while the swing
  // cannot be set down where it is, the swing lands on its spot within this long.
  float clock_rush_s = 0.03f;
};

struct FootState {
  glm::vec3 ankle_m{0.0f};  // current ankle position (world)
  float yaw_rad = 0.0f;     // foot heading
  bool planted = true;
  // Swing bookkeeping (valid while !planted).
  glm::vec3 from_m{0.0f};
  float from_yaw_rad = 0.0f;
  float phase = 0.0f;       // 0..1
  float swing_s = 0.45f;    // duration of this swing
  bool walking = false;     // lifted while walking (the launch profile)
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
  float head_height_m = 0.0f;    // tracked head height, for the gait phase (0 = unknown)
  std::array<glm::vec3, 2> wrist_m{};  // tracked wrists (0 = left), for the arm-swing phase
  bool wrists_valid = false;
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
  // True on the frame after a head-height minimum (the bob's double support).
  bool DetectBobMinimum(const StepperInput& in) noexcept;
  // +1 / -1 on the frame after an extreme of (right - left wrist) along the travel (+1: the
  // right wrist forward, so the right foot trails), else 0.
  int DetectArmExtreme(const StepperInput& in, float dt_s) noexcept;
  void Lift(int foot, float swing_s, bool walking) noexcept;
  [[nodiscard]] float ClockedSwing() const noexcept;  // swing duration of a clocked (head or arm) step

  StepperParams p_;
  std::array<FootState, 2> feet_{};
  glm::vec3 velocity_mps_{0.0f};
  glm::vec3 travel_slow_mps_{0.0f};
  std::int64_t last_t_ns_ = 0;
  int last_swung_ = 1;
  bool initialised_ = false;
  // Head bob tracking (gait phase).
  float head_smooth_m_ = 0.0f, head_prev_m_ = 0.0f, head_prev2_m_ = 0.0f, head_peak_m_ = 0.0f;
  int head_samples_ = 0;
  std::int64_t last_min_t_ns_ = 0;
  float step_period_s_ = 0.0f;  // 0 = not measured yet
  bool clocked_ = false;        // this frame's walk is timed by a clock: the head bob or the arm swing
  float clock_period_s_ = 0.0f; // step period of the clock timing this frame's walk
  // Arm-swing tracking (gait phase without a head bob).
  float arm_smooth_m_ = 0.0f, arm_prev_m_ = 0.0f, arm_prev2_m_ = 0.0f, arm_hi_m_ = 0.0f, arm_lo_m_ = 0.0f;
  int arm_samples_ = 0;
  int arm_last_sign_ = 0;
  std::int64_t arm_last_t_ns_ = 0;
  float arm_period_s_ = 0.0f;
  float fast_walk_s_ = 0.0f;    // how long the travel has been above arm_clock_speed_mps
  bool pending_lift_ = false;           // a head minimum's lift waits for double support
  std::int64_t pending_lift_t_ns_ = 0;  // ... since this minimum
  int pending_pick_ = -1;               // ... of this foot (-1: the sway or the trailing one)
};

}  // namespace proprio::ik
