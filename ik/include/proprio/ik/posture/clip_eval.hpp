// Scores a PostureClassifier on a clip without the solver. The body frame comes from the
// head alone, causally (docs/posture.md, "Scores"): support centre = the head's floor
// projection at the start; heading = head yaw dragged along past 15 deg (the paper's pelvis
// rule without the hands); after a step, the centre moves under the head once the head has
// been still (< 0.2 m/s) for 0.3 s, as re-planted feet would.
#pragma once

#include <array>
#include <map>
#include <vector>

#include <glm/vec2.hpp>

#include "proprio/ik/posture/classifier.hpp"
#include "proprio/ik/posture/clip.hpp"

namespace proprio::ik::posture {

class HeadOnlyBodyFrame {
 public:
  // The classifier input for `fr`; `last_state` is what the classifier said a frame ago.
  PostureInput Make(const ClipFrame& fr, float standing_head_height_m, Posture last_state);

 private:
  bool started_ = false;
  glm::vec2 centre_m_{0.0f};  // world x, z
  float heading_rad_ = 0.0f;
  float still_s_ = 0.0f;
  ClipFrame last_{};
};

std::vector<PostureOutput> ClassifyClip(const Clip& clip, PostureMode mode);

struct ClipScore {
  long frames = 0;   // frames that have a gt label
  long correct = 0;
  std::array<std::array<long, 4>, 4> confusion{};  // [gt][predicted], Posture order
  [[nodiscard]] double accuracy() const noexcept {
    return frames > 0 ? static_cast<double>(correct) / static_cast<double>(frames) : 0.0;
  }
};
ClipScore ScoreClip(const Clip& clip, const std::map<long, Posture>& gt, PostureMode mode);

}  // namespace proprio::ik::posture
