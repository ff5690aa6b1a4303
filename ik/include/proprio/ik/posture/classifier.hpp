// Crouch vs lean vs step from the head position (the paper's method and better ones).
// Inputs are in the *body frame* the solver maintains: origin on the floor under the
// standing pelvis (the support centre), x forward along the pelvis heading, y up (so z
// points to the user's right). The head's forward axis is the device's -Z (core/pose.hpp):
// looking along the heading means head_orientation_body * (0,0,-1) = (1,0,0).
#pragma once

#include <cstdint>

#include <glm/vec3.hpp>
#include <glm/gtc/quaternion.hpp>

#include "proprio/ik/body_io.hpp"
#include "proprio/ik/posture/improved.hpp"

namespace proprio::ik {

enum class PostureMode : std::uint8_t {
  paper_exact,     // the paper's printed formulas, implemented literally
  paper_sensible,  // the dimensionally consistent reading (docs/posture.md)
  improved,        // hysteresis, head velocity and pitch, hand cues (the default)
};

struct PostureInput {
  std::int64_t t_ns = 0;
  glm::vec3 head_body_m{0.0f};      // head position in the body frame described above
  glm::quat head_orientation_body{1.0f, 0.0f, 0.0f, 0.0f};
  glm::vec3 left_hand_body_m{0.0f};
  glm::vec3 right_hand_body_m{0.0f};
  bool hands_valid = false;
  float standing_head_height_m = 1.6f;  // calibrated head height when standing upright
  // The head in the world frame (+Y up) and the pelvis heading, for cues that must not move
  // with the body-frame origin (which follows the feet): head velocity, travel direction.
  glm::vec3 head_world_m{0.0f};
  float heading_rad = 0.0f;  // pelvis heading about +Y (0: facing -Z)
  bool head_world_valid = false;
};

struct PostureOutput {
  Posture state = Posture::stand;
  float confidence = 0.0f;  // 0..1
};

// Job-style classifier; keeps only the state its mode needs (hysteresis, velocity filters).
class PostureClassifier {
 public:
  explicit PostureClassifier(PostureMode mode = PostureMode::improved) noexcept : mode_(mode) {}
  [[nodiscard]] bool Validate(const PostureInput& in) const noexcept;
  // Returns false (and leaves `out` unchanged) when the input does not validate.
  bool Run(const PostureInput& in, PostureOutput& out) noexcept;
  void Reset() noexcept;
  [[nodiscard]] PostureMode mode() const noexcept { return mode_; }

 private:
  PostureMode mode_;
  posture::ImprovedParams params_{};  // one set for all users (docs/posture.md)
  posture::ImprovedState improved_{};
};

}  // namespace proprio::ik
