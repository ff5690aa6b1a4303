// The improved classifier: cues per frame (ClassifyCues), then a hold time (RunImproved).
#include "proprio/ik/posture/improved.hpp"

#include <algorithm>
#include <cmath>

#include "proprio/ik/posture/classifier.hpp"

namespace proprio::ik::posture {
namespace {

// Samples further apart than this do not give a speed (device drop-out, first frame).
constexpr float kMaxSpeedGap_s = 0.25f;
// Frame intervals do not add up exactly (60 Hz is 16.67 ms); a hold that has lasted within
// this of its time counts as done.
constexpr float kHoldSlack_s = 1e-4f;
// The warm-up averages at most this many samples (far longer than any filter's time).
constexpr int kWarmUpCap = 1000;
// A cue margin of 4 % of h (or of the enter speed) is full confidence.
constexpr float kConfidenceScaleFrac = 0.04f;

// Threshold with hysteresis: `inside` when below `threshold`, widened by `band` for the
// state we are already in so that noise at the edge does not flip it.
bool Below(float value, float threshold, float band, bool currently_inside, float& margin) {
  const float t = currently_inside ? threshold + band : threshold - band;
  margin = std::min(margin, std::abs(value - t));
  return value < t;
}

// Head forward is the device's -Z; its elevation above the body's horizontal plane.
float HeadPitch_rad(const glm::quat& q_body_head) noexcept {
  const glm::vec3 fwd = glm::normalize(q_body_head) * glm::vec3(0.0f, 0.0f, -1.0f);
  return std::asin(std::clamp(fwd.y, -1.0f, 1.0f));
}

}  // namespace

Posture ClassifyCues(const ImprovedParams& prm, const ImprovedCues& c, Posture current,
                     float& margin) noexcept {
  margin = 1.0f;
  const float band = prm.band_frac;
  // Step: the head travels fast while high enough that the legs are not folded.
  const float step_speed = current == Posture::step ? prm.step_exit_speed_mps
                                                    : prm.step_enter_speed_mps;
  float height_margin = 1.0f;
  const bool high_enough =
      !Below(c.height_frac, prm.step_min_height_frac, band, current != Posture::step,
             height_margin);
  const bool level = std::abs(c.vertical_speed_mps) < prm.step_max_vertical_ratio * c.speed_mps;
  if (c.speed_mps > step_speed && high_enough && level) {
    margin = std::min((c.speed_mps - step_speed) / prm.step_enter_speed_mps, height_margin);
    return Posture::step;
  }
  if (c.height_frac > prm.jump_height_frac) {
    margin = c.height_frac - prm.jump_height_frac;
    return Posture::step;
  }
  const bool was_low = current == Posture::crouch || current == Posture::lean;
  if (Below(c.height_frac, prm.crouch_height_frac, band, current == Posture::crouch, margin)) {
    return Posture::crouch;
  }
  if (!Below(c.height_frac, prm.lean_height_frac, band, was_low, margin)) return Posture::stand;
  // Head somewhat lower than standing: a bow keeps the hands up, a squat brings them down.
  if (Below(c.lowest_hand_frac, prm.hand_crouch_height_frac, band, current == Posture::crouch,
            margin)) {
    return Posture::crouch;
  }
  float lean_margin = 1.0f;
  const bool dropped = Below(c.height_frac, prm.lean_only_height_frac, band,
                             current == Posture::lean, lean_margin);
  const bool looking_down = c.pitch_rad < prm.lean_pitch_rad;
  if (dropped || looking_down) return Posture::lean;
  return Posture::stand;
}

void RunImproved(const ImprovedParams& prm, const PostureInput& in, ImprovedState& st,
                 PostureOutput& out) noexcept {
  const float h_m = in.standing_head_height_m;
  // Head velocity, low-passed as a vector. It is taken in the world when the caller gives
  // the world head: the body-frame origin follows the feet, so there a walking head looks
  // as if it stood over its support. A gap, backwards time or a change of frame restarts
  // the filter; a restarted filter averages its first samples (warm-up) instead of
  // starting from zero, so a clip or a tracking session that begins mid-walk is a step
  // within a few frames.
  const bool world = in.head_world_valid;
  const glm::vec3 head_m = world ? in.head_world_m : in.head_body_m;
  float dt_s = 0.0f;
  if (st.has_last) dt_s = static_cast<float>(in.t_ns - st.last_t_ns) * 1e-9f;
  if (st.has_last && dt_s > 0.0f && dt_s <= kMaxSpeedGap_s && world == st.last_was_world) {
    const glm::vec3 inst_mps = (head_m - st.last_head_m) / dt_s;
    // Capped: past the warm-up only the time constant matters, and a count that never
    // stops would overflow after months of uptime.
    if (st.velocity_samples < kWarmUpCap) ++st.velocity_samples;
    const float warm = 1.0f / static_cast<float>(st.velocity_samples);
    const float alpha = std::max(dt_s / (prm.speed_tau_s + dt_s), warm);
    st.velocity_mps += alpha * (inst_mps - st.velocity_mps);
    const float alpha_level = std::max(dt_s / (prm.level_tau_s + dt_s), warm);
    st.level_vertical_mps += alpha_level * (inst_mps.y - st.level_vertical_mps);
  } else {
    st.velocity_mps = glm::vec3(0.0f);
    st.level_vertical_mps = 0.0f;
    st.velocity_samples = 0;
    dt_s = 0.0f;
  }
  st.speed_mps = std::hypot(st.velocity_mps.x, st.velocity_mps.z);
  st.vertical_speed_mps = st.velocity_mps.y;
  st.last_head_m = head_m;
  st.last_was_world = world;
  st.last_t_ns = in.t_ns;
  st.has_last = true;

  ImprovedCues cues;
  cues.height_frac = (in.head_body_m.y + prm.height_lead_s * st.vertical_speed_mps) / h_m;
  cues.speed_mps = st.speed_mps;
  cues.vertical_speed_mps = st.level_vertical_mps;
  cues.pitch_rad = HeadPitch_rad(in.head_orientation_body);
  if (in.hands_valid) {
    cues.lowest_hand_frac = std::min(in.left_hand_body_m.y, in.right_hand_body_m.y) / h_m;
  }
  float margin = 0.0f;
  const Posture raw = ClassifyCues(prm, cues, st.reported, margin);

  // Hold time: a different state is reported only after it has persisted for hold_s
  // (step_exit_hold_s when leaving a step).
  if (raw == st.reported) {
    st.pending = raw;
    st.pending_s = 0.0f;
  } else if (raw == st.pending) {
    st.pending_s += dt_s;
  } else {
    st.pending = raw;
    st.pending_s = 0.0f;
  }
  const float hold_s = st.reported == Posture::step ? prm.step_exit_hold_s : prm.hold_s;
  if (raw != st.reported && st.pending_s >= hold_s - kHoldSlack_s) {
    st.reported = raw;
    st.pending_s = 0.0f;
  }
  // Confidence: the cue margin (in units of kConfidenceScaleFrac) while agreeing, lower
  // while a different state is pending.
  const float sure = std::clamp(margin / kConfidenceScaleFrac, 0.0f, 1.0f);
  out.state = st.reported;
  out.confidence = raw == st.reported ? 0.5f + 0.5f * sure : 0.5f * (1.0f - sure);
}

}  // namespace proprio::ik::posture
