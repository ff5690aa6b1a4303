// The full-body solver: headset + two controllers -> 22 VRM bones, posture, calibration.
// Order per frame: device offsets -> T-pose check -> heading -> posture -> pelvis ->
// spine (FABRIK) -> arms -> feet (stepper) -> legs -> teleport, one private member function
// each. All state lives in the solver; Run() allocates nothing and throws nothing.
#pragma once

#include <array>

#include "proprio/ik/arm_ik.hpp"
#include "proprio/ik/body_io.hpp"
#include "proprio/ik/body_oracle.hpp"
#include "proprio/ik/foot_stepper.hpp"
#include "proprio/ik/hand_offset.hpp"
#include "proprio/ik/head_offset.hpp"
#include "proprio/ik/pelvis_heading.hpp"
#include "proprio/ik/pelvis_placement.hpp"
#include "proprio/ik/posture/classifier.hpp"
#include "proprio/ik/posture/clip_eval.hpp"
#include "proprio/ik/skeleton.hpp"
#include "proprio/ik/teleport.hpp"
#include "proprio/ik/tpose_calibration.hpp"

namespace proprio::ik {

struct BodySolverConfig {
  HeadOffset head = OffsetFor(HeadsetOrigin::eye_midpoint);  // headset -> eyes -> skull base
  HandOffset right_hand = OffsetFor(ControllerModel::oculus_touch);
  HandOffset left_hand = Mirrored(OffsetFor(ControllerModel::oculus_touch));
  PostureMode posture_mode = PostureMode::improved;
  bool auto_tpose = true;  // recalibrate when a T-pose is held (reported, never silent)
  HeadingParams heading{};
  PelvisParams pelvis{};
  ArmParams arm{};
  StepperParams stepper{};
  TPoseParams tpose{};
  float spine_bend_limit_rad = 0.45f;  // per spine joint
  float chest_twist_share = 0.3f;      // of the head's and hands' yaw off the pelvis
  float travel_smoothing_s = 0.12f;    // low-pass of the body's travel velocity
  // Trunk uprightness from the neck's height: cosines of the trunk tilt at which the body
  // counts as fully bent (0) and fully upright (1). An upright body stands over its pelvis.
  float upright_cos_lo = 0.82f;  // ~35 deg
  float upright_cos_hi = 0.97f;  // ~14 deg
  // A walker is upright: the head's bob in gait (a few cm each step) comes from the legs,
  // not from the trunk bending. From lo to hi travel speed the body counts as upright
  // whatever the neck's height, as long as the neck is within walk_max_drop of standing.
  float walk_upright_lo_mps = 0.4f;
  float walk_upright_hi_mps = 0.8f;
  float walk_upright_max_drop = 0.2f;  // share of the trunk length (0 = off); gait bob is ~0.1
  float posture_bias_smoothing_s = 0.3f;  // easing of the posture state's effect on the pelvis
  // The pelvis follows the feet's centre through a critically damped spring of this time
  // constant: a foot that lands stops dead, and the hips (half its motion while bent)
  // stopped with it. The stepper still reads the feet unfiltered.
  float support_smoothing_s = 0.06f;
  // Soft reach of the legs' two-bone IK (share of the leg's length, two_bone_ik.hpp): the knee
  // of a leg straightening at a heel lift or a step's start no longer pops (knee jitter on the
  // Bandai walks 9-10 vs 2 ground truth, 0.05: 3-5). The bones stretch up to ~6 % near full
  // reach, and a leg never quite straightens (~13-22 deg of knee flexion at full reach).
  float leg_soft_reach_share = 0.05f;
  // Sideways part of the knee's pole (share of the foot's direction, + = outward): 0 puts the
  // knee in the plane of the foot. Mocap knees splay less than the 0.15 used before (crouch:
  // 2 cm outward of the hip-ankle line on average, ours 6); 0 is equal or better on every clip.
  float knee_out_share = 0.0f;
  // A standing body's hips stay nearer where it has been standing while the upper body sways:
  // they move this share of the way from under the neck to the neck's slow average (over
  // stance_memory_s), at most stance_hold_max_m (x stature / 1.75 m) away. Fades out from lo
  // to hi travel speed (walking).
  float stance_hold_share = 0.5f;
  float stance_memory_s = 4.0f;
  float stance_hold_max_m = 0.15f;
  float stance_hold_lo_mps = 0.2f;
  float stance_hold_hi_mps = 0.4f;
  TeleportParams teleport{};
};

// Extra per-frame diagnostics (not published in the shm frame).
struct BodyDiagnostics {
  GaitState gait = GaitState::idle;
  std::array<bool, 2> foot_planted{};
  float heading_rad = 0.0f;
  float lean_share = 0.0f;
  CalibrationEvent calibration{};
};

class BodySolver {
 public:
  explicit BodySolver(const BodySolverConfig& config = {}) noexcept;

  // Sets the body (e.g. a loaded profile, or manual values); counts as a calibration.
  void SetProfile(const BodyProfile& profile, std::int64_t t_ns) noexcept;
  [[nodiscard]] const BodyProfile& profile() const noexcept { return profile_; }
  [[nodiscard]] const BodyDimensions& dimensions() const noexcept { return body_; }
  // The controllers' hand offsets (a controller was assigned to a hand, or replaced on
  // hotplug). Takes effect from the next Run(); the rest of the state is kept.
  void SetHandOffsets(const HandOffset& left, const HandOffset& right) noexcept;

  // False when the head pose is missing or not finite (then Run leaves `out` untouched).
  [[nodiscard]] bool Validate(const BodyInput& in) const noexcept;
  bool Run(const BodyInput& in, BodyOutput& out) noexcept;
  void Reset() noexcept;
  [[nodiscard]] const BodyDiagnostics& diagnostics() const noexcept { return diag_; }
  // Analysis only (body_oracle.hpp): while set, Run() takes the oracle's values instead of its
  // own estimates. Caller-owned; nullptr (the default) turns it off.
  void SetOracle(const BodyOracle* oracle) noexcept { oracle_ = oracle; }

 private:
  void ApplyProfile(std::int64_t t_ns) noexcept;

  // Run()'s stages, in order (body_solver.cpp). A stage's inputs and outputs are its
  // arguments and result: small structs of this frame's values, on Run()'s stack. What a
  // stage keeps for the next frame is in the members below.
  struct Tracked;  // 1: head joint, wrists, forearms, hand orientations
  struct Trunk;    // the neck and the trunk's length
  struct Facing;   // 3: the pelvis heading and its frame
  struct Footing;  // where last frame's feet hold the body up
  struct Steps;    // 8: the stepper's feet and the femur heads
  struct Legs;     // 9: hip, knee, ankle, toes per side
  using SpinePoints = std::array<glm::vec3, 5>;  // 6: hips, spine, chest, upperChest, neck
  [[nodiscard]] Tracked ApplyDeviceOffsets(const BodyInput& in) const noexcept;
  void CalibrateOnTPose(std::int64_t t_ns, const Tracked& t) noexcept;
  [[nodiscard]] Trunk HangNeck(const Tracked& t) const noexcept;
  [[nodiscard]] Facing EstimateHeading(std::int64_t t_ns, const Tracked& t, const Trunk& k) noexcept;
  [[nodiscard]] Footing LastFooting(const Trunk& k, const Facing& f, float scale) const noexcept;
  void ClassifyPosture(std::int64_t t_ns, const Tracked& t, const Facing& f, const Footing& g) noexcept;
  [[nodiscard]] float Uprightness(const Trunk& k, float scale) const noexcept;
  [[nodiscard]] glm::vec3 StandingSway(std::int64_t t_ns, const Trunk& k, float scale) noexcept;
  [[nodiscard]] PelvisOutput SolvePelvis(std::int64_t t_ns, const Trunk& k, const Facing& f, const Footing& g,
                                         float upright, const glm::vec3& hips_xz) noexcept;
  [[nodiscard]] SpinePoints SolveSpine(const Trunk& k, const Facing& f, const PelvisOutput& po) const noexcept;
  [[nodiscard]] std::array<ArmOutput, 2> SolveArms(const Tracked& t, const Facing& f,
                                                   const SpinePoints& spine_m) noexcept;
  [[nodiscard]] Steps StepFeet(const BodyInput& in, const Tracked& t, const Trunk& k, const Facing& f,
                               const Footing& g, float scale, float upright, const glm::vec3& pelvis,
                               const glm::quat& q_pelvis) noexcept;
  [[nodiscard]] Legs SolveLegs(const Facing& f, const Steps& st) const noexcept;
  static void WriteJoints(const Tracked& t, const Facing& f, const PelvisOutput& po, const SpinePoints& spine_m,
                          const std::array<ArmOutput, 2>& arm, const Legs& legs, BodyOutput& out) noexcept;
  void Teleport(const BodyInput& in, const Tracked& t, BodyOutput& out) noexcept;

  BodySolverConfig cfg_;
  BodyProfile profile_{};
  BodyDimensions body_{};
  Calibration calibration_{};
  PelvisHeadingFilter heading_;
  PostureClassifier classifier_;
  // The paper's modes read the head in the frame the paper means: origin under where the
  // user stands (re-centred after a step), heading from the head (the posture harness's own
  // frame, so the standalone and in-solver scores agree). The improved mode reads the world.
  posture::HeadOnlyBodyFrame paper_frame_{};
  TPoseDetector tpose_;
  FootStepper stepper_;
  std::array<ArmSolver, 2> arms_;
  glm::vec3 last_pelvis_m_{0.0f};
  glm::vec3 last_neck_m_{0.0f};
  glm::vec3 neck_velocity_mps_{0.0f};
  glm::vec3 neck_slow_m_{0.0f};  // the neck's slow average over the floor (where the user stands)
  float posture_bias_ = 0.0f;  // eased crouch (+) / lean (-) confidence fed to the pelvis
  glm::vec3 support_smooth_m_{0.0f};   // the feet's centre as the pelvis follows it
  glm::vec3 support_rate_mps_{0.0f};   // ... and its rate
  std::int64_t last_t_ns_ = 0;
  PostureOutput posture_{};
  Locomotion locomotion_{};  // teleport arc and accumulated world offset (persists)
  int teleport_hand_ = 1;    // controller that aims (0 left, 1 right)
  BodyDiagnostics diag_{};
  const BodyOracle* oracle_ = nullptr;
  bool has_last_ = false;
};

}  // namespace proprio::ik
