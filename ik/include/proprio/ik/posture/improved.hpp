// The improved posture classifier (the default mode): per-frame cues from the head height,
// head speed and pitch and the hands, then hysteresis so the state does not chatter.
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
struct ImprovedParams {
  float step_enter_speed_mps = 0.60f;  // horizontal head speed that means the feet move
  float step_exit_speed_mps = 0.40f;
  // A squat also moves the head forward fast, but mostly downwards: horizontal speed only
  // counts as walking while the vertical speed is below this fraction of it.
  float step_max_vertical_ratio = 0.6f;
  // Upright head this far (horizontally) from the body-frame origin: the weight is ahead of
  // the feet, i.e. walking. Needed inside the solver, whose origin follows the feet, so the
  // head's body-frame speed alone under-reads walking (docs/posture.md).
  float step_offset_frac = 0.15f;
  float upright_height_frac = 0.95f;
  float jump_height_frac = 1.05f;      // head this far above standing: the feet left the floor
  float step_min_height_frac = 0.80f;  // no steps while the head is this low (squatting)
  float speed_tau_s = 0.10f;           // low-pass of the head speed
  float crouch_height_frac = 0.80f;    // head below this: the knees must be bent
  float lean_height_frac = 0.94f;      // head below this (and above crouch): bending
  float lean_only_height_frac = 0.90f; // below this a drop is a lean even when looking ahead
  float lean_pitch_rad = -0.60f;       // head pitched down past ~35 deg confirms a lean
                                       // (alone it does not: people stand looking down)
  float hand_crouch_height_frac = 0.42f;  // a hand this low with a dropped head: crouching
  float band_frac = 0.02f;             // hysteresis band on every height threshold
  float hold_s = 0.05f;                // a new state must persist this long to be reported
};

// Filter state; zero-initialised means "no previous sample".
struct ImprovedState {
  Posture reported = Posture::stand;
  Posture pending = Posture::stand;
  float pending_s = 0.0f;
  float speed_mps = 0.0f;           // low-passed horizontal head speed
  float vertical_speed_mps = 0.0f;  // low-passed vertical head speed (signed)
  glm::vec3 last_head_body_m{0.0f};
  std::int64_t last_t_ns = 0;
  bool has_last = false;
};

// One frame of the improved classifier. `in` must have passed PostureClassifier::Validate.
void RunImproved(const ImprovedParams& params, const PostureInput& in, ImprovedState& state,
                 PostureOutput& out) noexcept;

// The state the improved cues pick for one frame, before hysteresis in time (exposed for
// tests). `current` is the reported state, whose thresholds get the hysteresis band.
struct ImprovedCues {
  float height_frac = 1.0f;   // head height / standing head height
  float speed_mps = 0.0f;     // filtered horizontal head speed
  float vertical_speed_mps = 0.0f;
  float pitch_rad = 0.0f;     // head forward vector above the horizontal (down < 0)
  float lowest_hand_frac = 1.0f;  // lower hand height / h; 1 when the hands are invalid
  float offset_frac = 0.0f;       // horizontal head distance from the body-frame origin / h
};
[[nodiscard]] Posture ClassifyCues(const ImprovedParams& params, const ImprovedCues& cues,
                                   Posture current, float& margin) noexcept;

}  // namespace proprio::ik::posture
