// The improved classifier: cues per frame (ClassifyCues), then a hold time (RunImproved).
#include "proprio/ik/posture/improved.hpp"

#include <algorithm>
#include <cmath>

#include "proprio/ik/posture/classifier.hpp"

namespace proprio::ik::posture {
namespace {

// Samples further apart than this do not give a speed (device drop-out, first frame).
constexpr float kMaxSpeedGap_s = 0.25f;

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
  if (c.offset_frac > prm.step_offset_frac && c.height_frac > prm.upright_height_frac) {
    margin = std::min(c.offset_frac - prm.step_offset_frac, c.height_frac - prm.upright_height_frac);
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
  // Horizontal head speed, low-passed; a gap or backwards time restarts the filter.
  float dt_s = 0.0f;
  if (st.has_last) dt_s = static_cast<float>(in.t_ns - st.last_t_ns) * 1e-9f;
  if (st.has_last && dt_s > 0.0f && dt_s <= kMaxSpeedGap_s) {
    const glm::vec3 dp = in.head_body_m - st.last_head_body_m;
    const float inst_mps = std::hypot(dp.x, dp.z) / dt_s;
    const float alpha = dt_s / (prm.speed_tau_s + dt_s);
    st.speed_mps += alpha * (inst_mps - st.speed_mps);
    st.vertical_speed_mps += alpha * (dp.y / dt_s - st.vertical_speed_mps);
  } else {
    st.speed_mps = 0.0f;
    st.vertical_speed_mps = 0.0f;
    dt_s = 0.0f;
  }
  st.last_head_body_m = in.head_body_m;
  st.last_t_ns = in.t_ns;
  st.has_last = true;

  ImprovedCues cues;
  cues.height_frac = in.head_body_m.y / h_m;
  cues.speed_mps = st.speed_mps;
  cues.vertical_speed_mps = st.vertical_speed_mps;
  cues.offset_frac = std::hypot(in.head_body_m.x, in.head_body_m.z) / h_m;
  cues.pitch_rad = HeadPitch_rad(in.head_orientation_body);
  if (in.hands_valid) {
    cues.lowest_hand_frac = std::min(in.left_hand_body_m.y, in.right_hand_body_m.y) / h_m;
  }
  float margin = 0.0f;
  const Posture raw = ClassifyCues(prm, cues, st.reported, margin);

  // Hold time: a different state is reported only after it has persisted for hold_s.
  if (raw == st.reported) {
    st.pending = raw;
    st.pending_s = 0.0f;
  } else if (raw == st.pending) {
    st.pending_s += dt_s;
  } else {
    st.pending = raw;
    st.pending_s = 0.0f;
  }
  if (raw != st.reported && st.pending_s >= prm.hold_s) {
    st.reported = raw;
    st.pending_s = 0.0f;
  }
  // Confidence: the cue margin (in units of the band) while agreeing, lower while a
  // different state is pending.
  const float sure = std::clamp(margin / (2.0f * prm.band_frac), 0.0f, 1.0f);
  out.state = st.reported;
  out.confidence = raw == st.reported ? 0.5f + 0.5f * sure : 0.5f * (1.0f - sure);
}

}  // namespace proprio::ik::posture
