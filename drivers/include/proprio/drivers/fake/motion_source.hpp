// What a fake person really does: the true poses of the three tracked devices over time.
// Every fake sensor reading is synthesised from this, and tests compare against it.
#pragma once

#include <cstdint>
#include <string_view>

#include "proprio/core/pose.hpp"

namespace proprio::drivers::fake {

// Same four labels (and priority) as the body benchmark's ground truth (bvh_eval.py).
enum class Posture : std::uint8_t { unknown = 0, stand, crouch, lean, step };

[[nodiscard]] std::string_view to_string(Posture p) noexcept;

// World frame: right-handed, +Y up, -Z forward, metres, floor at y = 0.
struct BodyTruth {
  Pose T_world_head;
  Pose T_world_left;   // left-hand controller
  Pose T_world_right;  // right-hand controller
  std::int64_t source_frame = -1;  // clip frame number; -1 for synthetic parts (T-pose)
  Posture posture = Posture::unknown;
};

class MotionSource {
 public:
  virtual ~MotionSource() = default;
  // The truth at time t_ns (0 = start of the motion). False when t_ns is outside the
  // motion (t < 0, or past the end of a non-looping clip); `out` is then left unchanged.
  // const and allocation-free, so several fake devices may sample one source concurrently.
  virtual bool sample(std::int64_t t_ns, BodyTruth& out) const noexcept = 0;
  // Length of the motion; a looping source returns the length of one pass and keeps
  // answering sample() after it.
  [[nodiscard]] virtual std::int64_t duration_ns() const noexcept = 0;
  [[nodiscard]] virtual bool loops() const noexcept { return false; }
};

}  // namespace proprio::drivers::fake
