#include "proprio/ik/body_solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

#include "proprio/ik/bone_frames.hpp"
#include "proprio/ik/fabrik.hpp"
#include "proprio/ik/skeleton_pose.hpp"
#include "proprio/ik/two_bone_ik.hpp"

namespace proprio::ik {
namespace {
bool Finite(const glm::vec3& v) noexcept { return std::isfinite(v.x + v.y + v.z); }
bool Finite(const glm::quat& q) noexcept { return std::isfinite(q.x + q.y + q.z + q.w); }
bool Usable(const TrackedPose& t) noexcept {
  return t.valid && Finite(t.pose.position_m) && Finite(t.pose.orientation);
}
glm::vec3 Flat(const glm::vec3& v) noexcept { return {v.x, 0.0f, v.z}; }
constexpr float kHalfPi = 1.57079632679f;
}  // namespace

// The values one frame's stages hand on to the later ones. They live on Run()'s stack for
// one frame; what a stage keeps for the next frame is the solver's own state.

// 1: the tracked joints, 0 = left, 1 = right. An untracked hand has wrist 0, forearm up and
// the head's orientation.
struct BodySolver::Tracked {
  Pose head_pose{};     // the headset, orientation normalised
  glm::quat q_head{1.0f, 0.0f, 0.0f, 0.0f};
  glm::vec3 head{0.0f};  // the skull-base joint
  std::array<bool, 2> hand_ok{};
  std::array<glm::vec3, 2> wrist{};
  std::array<glm::vec3, 2> forearm{};
  std::array<glm::quat, 2> q_hand{};
};

struct BodySolver::Trunk {
  glm::vec3 neck{0.0f};
  float length_m = 0.0f;  // neck height - pelvis height of the standing body
};

// 3: the pelvis heading and its frame.
struct BodySolver::Facing {
  float heading_rad = 0.0f;
  glm::quat q_yaw{1.0f, 0.0f, 0.0f, 0.0f};
  glm::vec3 fwd{0.0f};
  glm::vec3 right{0.0f};
};

// Where last frame's feet hold the body up (floor, y = 0); under the neck before the
// stepper has feet.
struct BodySolver::Footing {
  glm::vec3 support{0.0f};   // the point the feet support
  glm::vec3 feet_mid{0.0f};  // between the ankles: the posture's body-frame origin
};

// 8: what the stepper made of the feet, and the femur heads it was given.
struct BodySolver::Steps {
  StepperOutput feet{};
  std::array<glm::vec3, 2> hip_m{};
};

// 9: the legs' joints.
struct BodySolver::Legs {
  std::array<glm::vec3, 2> hip_m{};
  std::array<glm::vec3, 2> knee_m{};
  std::array<glm::vec3, 2> ankle_m{};
  std::array<glm::vec3, 2> toes_m{};
};

BodySolver::BodySolver(const BodySolverConfig& config) noexcept
    : cfg_(config),
      heading_(config.heading),
      classifier_(config.posture_mode),
      tpose_(config.tpose),
      stepper_(config.stepper),
      arms_{ArmSolver(config.arm), ArmSolver(config.arm)} {
  ApplyProfile(0);
}

void BodySolver::ApplyProfile(std::int64_t t_ns) noexcept {
  const float span = profile_.wrist_span_m();
  body_ = MakeBodyDimensions(profile_.height_m(), span > 0.0f ? span : -1.0f);
  calibration_.height_m = body_.height_m;
  calibration_.arm_span_m = WristSpan(body_);
  calibration_.calibrated_at_ns = t_ns;
  calibration_.generation = profile_.generation;
}

void BodySolver::SetProfile(const BodyProfile& profile, std::int64_t t_ns) noexcept {
  profile_ = profile;
  ++profile_.generation;
  profile_.calibrated_at_ns = t_ns;
  ApplyProfile(t_ns);
  Reset();
}

void BodySolver::SetHandOffsets(const HandOffset& left, const HandOffset& right) noexcept {
  cfg_.left_hand = left;
  cfg_.right_hand = right;
}

void BodySolver::Reset() noexcept {
  heading_ = PelvisHeadingFilter(cfg_.heading);
  classifier_.Reset();
  paper_frame_ = posture::HeadOnlyBodyFrame{};
  tpose_.Reset();
  stepper_.Reset();
  for (auto& a : arms_) a.Reset();
  has_last_ = false;
}

bool BodySolver::Validate(const BodyInput& in) const noexcept { return Usable(in.head); }

bool BodySolver::Run(const BodyInput& in, BodyOutput& out) noexcept {
  if (!Validate(in)) return false;
  // The order matters beyond the arguments: the heading, the uprightness and the sway read
  // last frame's travel velocity, which StepFeet then updates.
  const Tracked tracked = ApplyDeviceOffsets(in);  // 1
  CalibrateOnTPose(in.t_ns, tracked);              // 2
  const Trunk trunk = HangNeck(tracked);
  const Facing facing = EstimateHeading(in.t_ns, tracked, trunk);  // 3
  // 4. Posture, then how upright the trunk is and where a standing body's hips sway to.
  const float scale = body_.height_m / 1.75f;  // thresholds scale with the body
  const Footing footing = LastFooting(trunk, facing, scale);
  ClassifyPosture(in.t_ns, tracked, facing, footing);
  const float upright = Uprightness(trunk, scale);
  const glm::vec3 hips_xz = StandingSway(in.t_ns, trunk, scale);
  const PelvisOutput po = SolvePelvis(in.t_ns, trunk, facing, footing, upright, hips_xz);  // 5
  const SpinePoints spine_m = SolveSpine(trunk, facing, po);                              // 6
  const std::array<ArmOutput, 2> arm = SolveArms(tracked, facing, spine_m);               // 7
  const Steps steps = StepFeet(in, tracked, trunk, facing, footing, scale, upright, spine_m[0],
                               po.orientation);  // 8
  const Legs legs = SolveLegs(facing, steps);    // 9
  WriteJoints(tracked, facing, po, spine_m, arm, legs, out);
  Teleport(in, tracked, out);  // 10

  // What the caller reads, and what the next frame starts from.
  out.posture = posture_.state;
  out.posture_confidence = posture_.confidence;
  out.calibration = calibration_;

  diag_.gait = steps.feet.gait;
  diag_.foot_planted = steps.feet.planted;
  diag_.heading_rad = facing.heading_rad;
  diag_.lean_share = po.lean_share;
  last_pelvis_m_ = spine_m[0];
  last_neck_m_ = trunk.neck;
  last_t_ns_ = in.t_ns;
  has_last_ = true;
  return true;
}

// 1. Device offsets: headset -> eyes -> skull-base joint, controllers -> wrists.
BodySolver::Tracked BodySolver::ApplyDeviceOffsets(const BodyInput& in) const noexcept {
  const BodyDimensions& b = body_;
  const glm::vec3 up{0.0f, 1.0f, 0.0f};
  Tracked t;
  t.q_head = glm::normalize(in.head.pose.orientation);
  t.head_pose = Pose{in.head.pose.position_m, t.q_head};
  t.head = t.head_pose.transform_point(HeadJointInDevice(cfg_.head, b));
  const std::array<const TrackedPose*, 2> hands{&in.left_hand, &in.right_hand};
  const std::array<const HandOffset*, 2> offsets{&cfg_.left_hand, &cfg_.right_hand};
  for (std::size_t s = 0; s < 2; ++s) {
    t.hand_ok[s] = Usable(*hands[s]);
    const Pose p{hands[s]->pose.position_m, glm::normalize(hands[s]->pose.orientation)};
    t.wrist[s] = t.hand_ok[s] ? WristFromDevice(p, *offsets[s]) : glm::vec3(0.0f);
    t.forearm[s] = t.hand_ok[s] ? ForearmDirection(p, *offsets[s]) : up;
    t.q_hand[s] = t.hand_ok[s] ? p.orientation : t.q_head;
  }
  return t;
}

// 2. T-pose: a held T-pose recalibrates the body, and the output says so.
void BodySolver::CalibrateOnTPose(std::int64_t t_ns, const Tracked& t) noexcept {
  diag_.calibration = CalibrationEvent{};
  if (!cfg_.auto_tpose) return;
  TPoseInput tp{t_ns, t.head, StatureFromHeadset(t.head_pose, cfg_.head), t.wrist[0], t.wrist[1],
                t.hand_ok[0] && t.hand_ok[1]};
  if (tpose_.Run(tp, diag_.calibration) && diag_.calibration.calibrated) {
    profile_.measured_height_m = diag_.calibration.height_m;
    profile_.measured_wrist_span_m = diag_.calibration.wrist_span_m;
    profile_.calibrated_at_ns = t_ns;
    ++profile_.generation;
    ApplyProfile(t_ns);
  }
}

// The neck hangs below the head along the head's own up axis (nodding moves it).
BodySolver::Trunk BodySolver::HangNeck(const Tracked& t) const noexcept {
  const BodyDimensions& b = body_;
  Trunk k;
  k.neck = t.head - t.q_head * glm::vec3(0.0f, b.head_joint_height_m - b.neck_height_m, 0.0f);
  k.length_m = b.neck_height_m - b.pelvis_height_m;
  return k;
}

// 3. Heading: gaze plus the hands in front of the pelvis, with 15 deg hysteresis.
BodySolver::Facing BodySolver::EstimateHeading(std::int64_t t_ns, const Tracked& t,
                                               const Trunk& k) noexcept {
  const glm::vec3 up{0.0f, 1.0f, 0.0f};
  const glm::quat& q_head = t.q_head;
  // The first frame has no pelvis yet: it hangs straight below the neck.
  if (!has_last_) {
    last_pelvis_m_ = k.neck - up * k.length_m;
  }
  HeadingInput hi;
  hi.t_ns = t_ns;
  hi.gaze = q_head * glm::vec3(0.0f, 0.0f, -1.0f) - (q_head * glm::vec3(0.0f, 0.0f, -1.0f)).y * (q_head * up);
  hi.head_m = t.head;
  hi.pelvis_m = last_pelvis_m_;
  hi.left_hand_m = t.wrist[0];
  hi.right_hand_m = t.wrist[1];
  hi.left_valid = t.hand_ok[0];
  hi.right_valid = t.hand_ok[1];
  hi.travel_speed_mps = has_last_ ? glm::length(neck_velocity_mps_) : 0.0f;
  HeadingOutput ho;
  if (!heading_.Run(hi, ho)) ho.heading_rad = HeadingOf(q_head);
  Facing f;
  f.heading_rad = oracle_ != nullptr && oracle_->heading ? oracle_->heading_rad : ho.heading_rad;
  f.q_yaw = HeadingRotation(f.heading_rad);
  f.fwd = f.q_yaw * glm::vec3(0.0f, 0.0f, -1.0f);
  f.right = f.q_yaw * glm::vec3(1.0f, 0.0f, 0.0f);
  return f;
}

BodySolver::Footing BodySolver::LastFooting(const Trunk& k, const Facing& f, float scale) const noexcept {
  const bool feet_known = has_last_ && stepper_.initialised();
  const std::array<FootState, 2>& feet = stepper_.feet();
  Footing g;
  g.support = feet_known ? stepper_.SupportCentre(f.heading_rad, scale) : Flat(k.neck);
  g.feet_mid = feet_known ? Flat(0.5f * (feet[0].ankle_m + feet[1].ankle_m)) : Flat(k.neck);
  return g;
}

// 4. Posture, in the body frame (origin: between the feet, x forward, y up, z right).
void BodySolver::ClassifyPosture(std::int64_t t_ns, const Tracked& t, const Facing& f,
                                 const Footing& g) noexcept {
  const BodyDimensions& b = body_;
  const glm::vec3 up{0.0f, 1.0f, 0.0f};
  const glm::vec3& head = t.head;
  const glm::quat& q_head = t.q_head;
  const glm::quat q_world_body = f.q_yaw * glm::angleAxis(kHalfPi, up);
  const auto to_body = [&](const glm::vec3& p) {
    const glm::vec3 d = p - g.feet_mid;
    return glm::vec3(glm::dot(d, f.fwd), p.y, glm::dot(d, f.right));
  };
  PostureInput pi;
  pi.t_ns = t_ns;
  pi.head_body_m = to_body(head);
  pi.head_orientation_body = glm::conjugate(q_world_body) * q_head;
  pi.left_hand_body_m = to_body(t.wrist[0]);
  pi.right_hand_body_m = to_body(t.wrist[1]);
  pi.hands_valid = t.hand_ok[0] && t.hand_ok[1];
  pi.standing_head_height_m = b.head_joint_height_m;
  pi.head_world_m = head;
  pi.heading_rad = f.heading_rad;
  pi.head_world_valid = true;
  if (cfg_.posture_mode != PostureMode::improved) {
    posture::ClipFrame cf;
    cf.time_s = static_cast<double>(t_ns) * 1e-9;
    cf.head_m = head;
    cf.head_q = q_head;
    cf.left_hand_m = t.hand_ok[0] ? t.wrist[0] : glm::vec3(std::numeric_limits<float>::quiet_NaN());
    cf.right_hand_m = t.hand_ok[1] ? t.wrist[1] : glm::vec3(std::numeric_limits<float>::quiet_NaN());
    pi = paper_frame_.Make(cf, b.head_joint_height_m, has_last_ ? posture_.state : Posture::stand);
  }
  classifier_.Run(pi, posture_);
}

// How upright the trunk must be for this neck height (1: standing/walking, 0: bent ~35
// deg or more). An upright body stands over its pelvis, a bent one over its feet.
float BodySolver::Uprightness(const Trunk& k, float scale) const noexcept {
  const BodyDimensions& b = body_;
  const glm::vec3& neck = k.neck;
  const float trunk = k.length_m;
  const float cos_lo = cfg_.upright_cos_lo, cos_hi = cfg_.upright_cos_hi;
  const float trunk_upright = std::clamp(
      (neck.y - (b.pelvis_height_m + trunk * cos_lo)) / (trunk * (cos_hi - cos_lo)), 0.0f, 1.0f);
  float upright = trunk_upright;
  if (has_last_ && cfg_.walk_upright_max_drop > 0.0f) {
    const float speed_mps = glm::length(neck_velocity_mps_);
    const float walk = std::clamp((speed_mps - cfg_.walk_upright_lo_mps * scale) /
                                      std::max((cfg_.walk_upright_hi_mps - cfg_.walk_upright_lo_mps) * scale, 1e-3f),
                                  0.0f, 1.0f);
    // Faded out over the last half of the allowed drop, so a walker who crouches eases into it.
    const float drop = std::max(b.pelvis_height_m + trunk - neck.y, 0.0f) / trunk;
    const float near_standing = std::clamp(2.0f * (1.0f - drop / cfg_.walk_upright_max_drop), 0.0f, 1.0f);
    upright = std::max(upright, walk * near_standing);
  }
  return upright;
}

// Standing sway: the hips stay nearer where the user has been standing (the neck's slow
// average over the floor) while the upper body sways about them. Mocap: pelvis - neck =
// -0.6 to -1.2 x (neck - feet) on every standing clip. Off while walking, where the
// average follows the neck quickly so a stop starts from where the user is.
glm::vec3 BodySolver::StandingSway(std::int64_t t_ns, const Trunk& k, float scale) noexcept {
  const glm::vec3& neck = k.neck;
  const float dt_s = has_last_ && t_ns > last_t_ns_
                         ? std::min(static_cast<float>(t_ns - last_t_ns_) * 1e-9f, 0.1f)
                         : 0.0f;
  const float speed_mps = has_last_ ? glm::length(neck_velocity_mps_) : 0.0f;
  // Smoothstep, not a clamped ramp: the ramp's kinks at either end stepped the hips' speed.
  const float moving = SmoothStep(std::clamp((speed_mps - cfg_.stance_hold_lo_mps * scale) /
                                                 std::max((cfg_.stance_hold_hi_mps - cfg_.stance_hold_lo_mps) * scale, 1e-3f),
                                             0.0f, 1.0f));
  const float tau_s = cfg_.stance_memory_s + (cfg_.travel_smoothing_s - cfg_.stance_memory_s) * moving;
  if (!has_last_) neck_slow_m_ = Flat(neck);
  neck_slow_m_ += (dt_s / (tau_s + dt_s)) * (Flat(neck) - neck_slow_m_);
  glm::vec3 to_slow = neck_slow_m_ - Flat(neck);
  const float max_m = cfg_.stance_hold_max_m * scale;
  const float len_m = glm::length(to_slow);
  if (len_m > max_m) to_slow *= max_m / len_m;
  return Flat(neck) + to_slow * (cfg_.stance_hold_share * (1.0f - moving));
}

// 5. Pelvis from the neck and the posture; walking (upright, feet lagging) is not a lean.
PelvisOutput BodySolver::SolvePelvis(std::int64_t t_ns, const Trunk& k, const Facing& f, const Footing& g,
                                     float upright, const glm::vec3& hips_xz) noexcept {
  const BodyDimensions& b = body_;
  const glm::vec3& neck = k.neck;
  const glm::vec3& support = g.support;
  PelvisInput pin;
  pin.neck_m = neck;
  // The feet's centre as the hips follow it (critically damped; implicit Euler, so stable at
  // any frame rate), and the upright share eased with a smoothstep for the pelvis only: the
  // clamped ramp's kinks as the trunk starts and stops bending stepped the hips' speed (bow:
  // 4 of its 5 pelvis jerk peaks). The stepper's balance point keeps the plain ramp, so no
  // step decision moves.
  if (!has_last_ || cfg_.support_smoothing_s <= 0.0f) {
    support_smooth_m_ = support;
    support_rate_mps_ = glm::vec3(0.0f);
  } else if (t_ns > last_t_ns_) {
    const float dt_s = std::min(static_cast<float>(t_ns - last_t_ns_) * 1e-9f, 0.1f);
    const float w = 1.0f / cfg_.support_smoothing_s;
    support_rate_mps_ = (support_rate_mps_ + (dt_s * w * w) * (support - support_smooth_m_)) /
                        (1.0f + 2.0f * w * dt_s + w * w * dt_s * dt_s);
    support_smooth_m_ += support_rate_mps_ * dt_s;
  }
  const float upright_pelvis = SmoothStep(upright);
  pin.support_centre_m = support_smooth_m_ + (Flat(neck) - support_smooth_m_) * upright_pelvis;
  pin.feet_centre_m = support_smooth_m_;
  pin.heading_rad = f.heading_rad;
  pin.standing_pelvis_height_m = b.pelvis_height_m;
  pin.trunk_length_m = k.length_m;
  // The classifier's crouch/lean call scales the hips' back shift; eased in and out so a
  // state change does not snap the pelvis (jitter).
  {
    const float target = posture_.state == Posture::crouch ? posture_.confidence
                         : posture_.state == Posture::lean ? -posture_.confidence
                                                           : 0.0f;
    const float dt_s = has_last_ && t_ns > last_t_ns_
                           ? std::min(static_cast<float>(t_ns - last_t_ns_) * 1e-9f, 0.1f)
                           : 0.0f;
    posture_bias_ = has_last_ ? posture_bias_ + (dt_s / (cfg_.posture_bias_smoothing_s + dt_s)) * (target - posture_bias_)
                              : target;
  }
  pin.posture = posture_bias_ >= 0.0f ? Posture::crouch : Posture::lean;
  pin.posture_confidence = std::fabs(posture_bias_);
  PelvisOutput po = PlacePelvis(cfg_.pelvis, pin);
  // Applied after the placement (not as its support point), so the bend direction there does
  // not flip as the sway crosses the average (that made the hips jitter).
  po.pelvis_m += (hips_xz - Flat(neck)) * upright_pelvis;
  if (oracle_ != nullptr) {
    if (oracle_->pelvis_xz) po.pelvis_m = glm::vec3(oracle_->pelvis_m.x, po.pelvis_m.y, oracle_->pelvis_m.z);
    if (oracle_->pelvis_y) po.pelvis_m.y = oracle_->pelvis_m.y;
  }
  return po;
}

// 6. Spine: FABRIK hips -> neck with bend limits; the head is exact by construction.
BodySolver::SpinePoints BodySolver::SolveSpine(const Trunk& k, const Facing& f,
                                               const PelvisOutput& po) const noexcept {
  const BodyDimensions& b = body_;
  const glm::vec3 up{0.0f, 1.0f, 0.0f};
  const std::array<float, 4> spine_len{b.spine_height_m - b.pelvis_height_m,
                                       b.chest_height_m - b.spine_height_m,
                                       b.upper_chest_height_m - b.chest_height_m,
                                       b.neck_height_m - b.upper_chest_height_m};
  FabrikJob fab;
  // Each frame from the rest shape, not last frame's world shape (that left a walker's spine
  // bowed against the travel). A pelvis nearer the neck than the trunk's length bows the back
  // out behind, as the mocap spines do when the trunk flexes.
  fab.start_at_rest = true;
  fab.bow_direction = -f.fwd;
  fab.lengths_m = spine_len;
  fab.root_m = po.pelvis_m;
  fab.target_m = k.neck;
  fab.max_bend_rad = cfg_.spine_bend_limit_rad;
  fab.root_direction = po.orientation * up;
  SpinePoints spine_m{};  // rewritten from rest
  fab.points_m = spine_m;
  fab.Run();
  return spine_m;
}

// 7. Arms: chest turned partly towards the gaze and the hands.
std::array<ArmOutput, 2> BodySolver::SolveArms(const Tracked& t, const Facing& f,
                                               const SpinePoints& spine_m) noexcept {
  const glm::vec3 up{0.0f, 1.0f, 0.0f};
  const float heading = f.heading_rad;
  const glm::vec3& pelvis = spine_m[0];
  const float head_yaw_off = WrapPi(HeadingOf(t.q_head) - heading);
  float hands_yaw_off = 0.0f;
  if (t.hand_ok[0] && t.hand_ok[1]) {
    // Faded in as the hands' midpoint comes forward (5 -> 20 cm), so the chest never snaps.
    const glm::vec3 mid = Flat(0.5f * (t.wrist[0] + t.wrist[1]) - pelvis);
    const float w = std::clamp((glm::dot(mid, f.fwd) - 0.05f) / 0.15f, 0.0f, 1.0f);
    if (w > 0.0f) hands_yaw_off = w * WrapPi(std::atan2(-mid.x, -mid.z) - heading);
  }
  const float chest_yaw = heading + std::clamp(cfg_.chest_twist_share * (head_yaw_off + hands_yaw_off), -0.6f, 0.6f);
  const glm::quat q_chest = BoneOrientation(HeadingRotation(chest_yaw), up, spine_m[4] - spine_m[2]);
  std::array<ArmOutput, 2> arm{};
  for (std::size_t s = 0; s < 2; ++s) {
    ArmInput ai;
    ai.side = static_cast<int>(s);
    ai.upper_chest_m = spine_m[3];
    ai.torso = q_chest;
    ai.wrist_target_m = t.wrist[s];
    ai.forearm_dir = t.forearm[s];
    ai.hand_orientation = t.q_hand[s];
    ai.hand_valid = t.hand_ok[s];
    ai.body = &body_;
    arms_[s].Run(ai, arm[s]);
    if (t.hand_ok[s]) arm[s].wrist_m = t.wrist[s];  // the hand is where the controller says
  }
  return arm;
}

// 8. Feet: planted unless the stepper moves one.
BodySolver::Steps BodySolver::StepFeet(const BodyInput& in, const Tracked& t, const Trunk& k,
                                       const Facing& f, const Footing& g, float scale, float upright,
                                       const glm::vec3& pelvis, const glm::quat& q_pelvis) noexcept {
  const BodyDimensions& b = body_;
  const glm::vec3& neck = k.neck;
  const float trunk = k.length_m;
  const glm::vec3& support = g.support;
  StepperInput si;
  si.t_ns = in.t_ns;
  // Balance point: an upright body stands over its pelvis; a bent one over its feet, so
  // crouching and leaning never walk the feet (unless the neck gets out of reach).
  const glm::vec3 reach = Flat(neck) - support;
  const float reach_m = glm::length(reach);
  glm::vec3 balance = support + reach * upright;
  if (reach_m > trunk) balance += reach * ((reach_m - trunk) / reach_m);  // out of reach
  // Travel: the neck's smoothed horizontal velocity, only while upright.
  if (has_last_ && in.t_ns > last_t_ns_) {
    const float dt_s = std::min(static_cast<float>(in.t_ns - last_t_ns_) * 1e-9f, 0.1f);
    const glm::vec3 v = Flat(neck - last_neck_m_) / dt_s;
    neck_velocity_mps_ += (dt_s / (cfg_.travel_smoothing_s + dt_s)) * (v - neck_velocity_mps_);
  } else if (!has_last_) {
    neck_velocity_mps_ = glm::vec3(0.0f);
  }
  si.balance_m = balance;
  si.velocity_mps = neck_velocity_mps_ * upright;
  si.heading_rad = f.heading_rad;
  si.ankle_height_m = b.ankle_height_m;
  si.scale = scale;
  si.head_height_m = t.head.y;
  si.wrist_m = t.wrist;
  // The arm swing is a gait cue only from tracked hands, not from the arm model's.
  si.wrists_valid = t.hand_ok[0] && t.hand_ok[1] && !in.left_hand.position_inferred && !in.right_hand.position_inferred;
  for (std::size_t s = 0; s < 2; ++s) {
    const float side = s == 0 ? -1.0f : 1.0f;
    si.hip_m[s] = pelvis + q_pelvis * glm::vec3(side * b.hip_half_width_m, -b.hip_drop_m, 0.0f);
  }
  si.leg_length_m = 0.999f * (b.thigh_m + b.shin_m);
  Steps st;
  stepper_.Run(si, st.feet);
  if (oracle_ != nullptr) {
    for (std::size_t s = 0; s < 2; ++s) {
      if (oracle_->ankles_xz) st.feet.ankle_m[s] = glm::vec3(oracle_->ankle_m[s].x, st.feet.ankle_m[s].y, oracle_->ankle_m[s].z);
      if (oracle_->ankles_y) st.feet.ankle_m[s].y = oracle_->ankle_m[s].y;
    }
  }
  st.hip_m = si.hip_m;
  return st;
}

// 9. Legs: two-bone IK, knee over the toes.
BodySolver::Legs BodySolver::SolveLegs(const Facing& f, const Steps& st) const noexcept {
  const BodyDimensions& b = body_;
  const StepperOutput& so = st.feet;
  Legs l;
  for (std::size_t s = 0; s < 2; ++s) {
    const float side = s == 0 ? -1.0f : 1.0f;
    const glm::vec3 hip = st.hip_m[s];
    const glm::vec3 foot_fwd{-std::sin(so.foot_yaw_rad[s]), 0.0f, -std::cos(so.foot_yaw_rad[s])};
    TwoBoneInput leg;
    leg.root_m = hip;
    leg.target_m = so.ankle_m[s];
    leg.upper_m = b.thigh_m;
    leg.lower_m = b.shin_m;
    leg.pole = foot_fwd + cfg_.knee_out_share * side * f.right;
    leg.fallback_pole = f.fwd;
    leg.min_flex_rad = 0.0f;
    leg.max_flex_rad = 2.6f;
    leg.soft_m = cfg_.leg_soft_reach_share * (b.thigh_m + b.shin_m);
    const TwoBoneOutput r = SolveTwoBone(leg);
    glm::vec3 ankle = r.end_m;
    ankle.y = std::max(ankle.y, b.ankle_height_m);  // never through the floor
    glm::vec3 knee = r.middle_m;
    knee.y = std::max(knee.y, 0.05f);
    l.hip_m[s] = hip;
    l.knee_m[s] = knee;
    l.ankle_m[s] = ankle;
    glm::vec3 toes = ankle + foot_fwd * b.foot_length_m;
    toes.y = std::max(ankle.y - 0.6f * b.ankle_height_m, 0.02f);
    l.toes_m[s] = toes;
  }
  return l;
}

// The solved joints into the output: positions, bone orientations (the tracked head and
// hands keep their devices' own), and which joints are tracked.
void BodySolver::WriteJoints(const Tracked& t, const Facing& f, const PelvisOutput& po,
                             const SpinePoints& spine_m, const std::array<ArmOutput, 2>& arm,
                             const Legs& legs, BodyOutput& out) noexcept {
  const glm::vec3 up{0.0f, 1.0f, 0.0f};
  std::array<glm::vec3, kBoneCount> p{};
  p[index(Bone::hips)] = spine_m[0];
  p[index(Bone::spine)] = spine_m[1];
  p[index(Bone::chest)] = spine_m[2];
  p[index(Bone::upperChest)] = spine_m[3];
  p[index(Bone::neck)] = spine_m[4];
  p[index(Bone::head)] = t.head;
  for (std::size_t s = 0; s < 2; ++s) {
    const std::size_t o = s * 4;
    p[index(Bone::leftShoulder) + o] = arm[s].clavicle_m;
    p[index(Bone::leftUpperArm) + o] = arm[s].shoulder_m;
    p[index(Bone::leftLowerArm) + o] = arm[s].elbow_m;
    p[index(Bone::leftHand) + o] = arm[s].wrist_m;
    p[index(Bone::leftUpperLeg) + o] = legs.hip_m[s];
    p[index(Bone::leftLowerLeg) + o] = legs.knee_m[s];
    p[index(Bone::leftFoot) + o] = legs.ankle_m[s];
    p[index(Bone::leftToes) + o] = legs.toes_m[s];
  }

  WriteJointPoses(p, f.q_yaw, out);
  out.joints_world[index(Bone::hips)].orientation = po.orientation;
  out.joints_world[index(Bone::head)].orientation = t.q_head;
  for (std::size_t s = 0; s < 2; ++s) {
    const std::size_t o = s * 4;
    const glm::vec3 fore_axis = SafeNormalize(arm[s].wrist_m - arm[s].elbow_m, -up);
    out.joints_world[index(Bone::leftLowerArm) + o].orientation =
        glm::angleAxis(arm[s].forearm_twist_rad, fore_axis) * out.joints_world[index(Bone::leftLowerArm) + o].orientation;
    if (t.hand_ok[s]) out.joints_world[index(Bone::leftHand) + o].orientation = t.q_hand[s];
  }
  for (std::size_t i = 0; i < kBoneCount; ++i) out.joint_flags[i] = kJointInferred | kJointValid;
  out.joint_flags[index(Bone::head)] = kJointTracked | kJointValid;
  for (std::size_t s = 0; s < 2; ++s) {
    out.joint_flags[index(Bone::leftHand) + s * 4] =
        t.hand_ok[s] ? (kJointTracked | kJointValid) : (kJointInferred | kJointValid);
  }
}

// 10. Teleport (second engineer's TeleportJob): the hand whose button is held aims; the
// same hand's release confirms. Joints stay in play space (the frame the device poses are
// in); world_offset (T_world_play) maps them into the virtual world.
void BodySolver::Teleport(const BodyInput& in, const Tracked& t, BodyOutput& out) noexcept {
  const std::array<const TrackedPose*, 2> hands{&in.left_hand, &in.right_hand};
  const std::array<const ControllerInput*, 2> pads{&in.left_input, &in.right_input};
  if (!locomotion_.arc_active) {
    if (pads[1]->teleport_pressed) teleport_hand_ = 1;
    else if (pads[0]->teleport_pressed) teleport_hand_ = 0;
  }
  const auto th = static_cast<std::size_t>(teleport_hand_);
  TeleportJob tj;
  tj.params = cfg_.teleport;
  tj.T_play_aim = Pose{hands[th]->pose.position_m, t.q_hand[th]};
  tj.aim_valid = t.hand_ok[th];
  tj.T_play_head = t.head_pose;
  tj.controller = *pads[th];
  tj.locomotion = &locomotion_;
  tj.Run();  // clears `teleported` even when it cannot run (no aim pose)
  out.locomotion = locomotion_;
}

}  // namespace proprio::ik
