// Offline clips for scoring the classifier: the sparse-input CSV and the ground-truth
// `state` column written by shared/tools/bvh_eval.py (formats: shared/docs/body-benchmark.md).
// Not for the hot path: these allocate and parse text.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "proprio/ik/body_io.hpp"

namespace proprio::ik::posture {

struct ClipFrame {
  long frame = 0;
  double time_s = 0.0;
  glm::vec3 head_m{0.0f};  // the headset point, world (canonical: +Y up, floor y = 0)
  glm::quat head_q{1.0f, 0.0f, 0.0f, 0.0f};
  glm::vec3 left_hand_m{0.0f};
  glm::vec3 right_hand_m{0.0f};
};

struct Clip {
  float hmd_height_m = 0.0f;  // from `# calib_hmd_height_m=`
  // From `# calib_head_height_m=` (the head joint, skull base) and `# hmd_offset_m=`: the
  // export puts the headset at head joint + R_head * offset. 0 / zero when absent.
  float head_joint_height_m = 0.0f;
  glm::vec3 hmd_offset_m{0.0f};
  std::vector<ClipFrame> frames;
};

// Both return false with a one-line reason a person understands.
bool ReadSparseClip(const std::string& path, Clip& clip, std::string& error);
bool ReadGtStates(const std::string& path, std::map<long, Posture>& states, std::string& error);

[[nodiscard]] const char* PostureName(Posture s) noexcept;
// "stand" / "crouch" / "lean" / "step"; false for anything else.
bool ParsePosture(const std::string& name, Posture& out) noexcept;

}  // namespace proprio::ik::posture
