// The improved posture classifier (the default mode): per-frame cues from the head height,
// the head's world velocity and pitch and the hands, then hysteresis so the state does not
// chatter. It never looks at the body-frame origin, so it gives the same answer inside the
// solver (origin between the feet) and in the head-only harness (clip_eval.hpp).
// docs/posture.md explains each cue and how the one parameter set was chosen.
#pragma once

#include <cstdint>

#include <glm/vec3.hpp>

#include "proprio/ik/body_io.hpp"

namespace proprio::ik {
struct PostureInput;
struct PostureOutput;
}  // namespace proprio::ik

namespace proprio::ik::posture {

// One parameter set for every user; heights are fractions of the standing head height h.
// Chosen on the 13 shared clips together, never per clip (docs/posture.md, "How the
// parameters were chosen", also lists what the neighbouring values score).
struct ImprovedParams {
  // Step = the feet move. Walking carries the head along at 0.8-1.6 m/s; a standing user's
  // head sways and nods at up to ~0.5 m/s, but that motion goes back and forth, so the speed
  // is that of the low-passed velocity *vector* (in the world: the body-frame origin follows
  // the feet, so a body-frame velocity under-reads walking).
  float step_enter_speed_mps = 0.50f;
  float step_exit_speed_mps = 0.30f;
  // A squat also moves the head forward fast, but mostly downwards: horizontal speed only
  // counts as walking while the vertical speed is below this fraction of it. That vertical
  // speed has its own, faster low-pass: a squat starts with the head tipping forward, and
  // the slower filter would see the descent only after the forward motion.
  float step_max_vertical_ratio = 0.4f;
  float level_tau_s = 0.05f;
  float jump_height_frac = 1.05f;      // head this far above standing: the feet left the floor
  float step_min_height_frac = 0.80f;  // no steps while the head is this low (squatting)
  float speed_tau_s = 0.15f;           // low-pass of the head velocity
  // The height cues look this far ahead along the filtered vertical speed. The labels follow
  // the knees and the trunk, which lead the head; this cancels the lag of the filter and hold.
  float height_lead_s = 0.05f;
  float crouch_height_frac = 0.82f;    // head below this: the knees must be bent
  float lean_height_frac = 0.95f;      // head below this (and above crouch): bending
  float lean_only_height_frac = 0.92f; // below this a drop is a lean even when looking ahead
  float lean_pitch_rad = -0.50f;       // head pitched down past ~29 deg confirms a lean
                                       // (alone it does not: people stand looking down)
  float hand_crouch_height_frac = 0.48f;  // a hand this low with a dropped head: crouching
  float band_frac = 0.005f;            // hysteresis band on every height threshold
  float hold_s = 0.03f;                // a new state must persist this long to be reported
  // Leaving a step takes longer: the feet finish their last step after the head has slowed.
  float step_exit_hold_s = 0.10f;
};

// Filter state; zero-initialised means "no previous sample".
struct ImprovedState {
  Posture reported = Posture::stand;
  Posture pending = Posture::stand;
  float pending_s = 0.0f;
  glm::vec3 velocity_mps{0.0f};  // low-passed head velocity (world when given, else body)
  int velocity_samples = 0;      // samples since the filter (re)started; warms the low-pass up
  float speed_mps = 0.0f;           // horizontal part of velocity_mps
  float vertical_speed_mps = 0.0f;  // vertical part (signed)
  float level_vertical_mps = 0.0f;  // vertical speed through the faster level_tau_s filter
  glm::vec3 last_head_m{0.0f};
  bool last_was_world = false;      // which frame last_head_m is in
  std::int64_t last_t_ns = 0;
  bool has_last = false;
};

// One frame of the improved classifier. `in` must have passed PostureClassifier::Validate.
void RunImproved(const ImprovedParams& params, const PostureInput& in, ImprovedState& state,
                 PostureOutput& out) noexcept;

// The state the improved cues pick for one frame, before hysteresis in time (exposed for
// tests). `current` is the reported state, whose thresholds get the hysteresis band.
struct ImprovedCues {
  float height_frac = 1.0f;   // head height / standing head height (RunImproved adds the lead)
  float speed_mps = 0.0f;     // filtered horizontal head speed
  float vertical_speed_mps = 0.0f;  // for the level check (the faster filter)
  float pitch_rad = 0.0f;     // head forward vector above the horizontal (down < 0)
  float lowest_hand_frac = 1.0f;  // lower hand height / h; 1 when the hands are invalid
};
[[nodiscard]] Posture ClassifyCues(const ImprovedParams& params, const ImprovedCues& cues,
                                   Posture current, float& margin) noexcept;

}  // namespace proprio::ik::posture
