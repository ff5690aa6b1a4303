// Reader of the 17-joint CSV of `bvh_eval.py` (its ground truth, or a solver's output):
// frame,time_s,<joint>_x,<joint>_y,<joint>_z,... Offline tooling only, not the hot path.
#pragma once

#include <map>
#include <string>

#include <glm/vec3.hpp>

namespace proprio::ik::io {

struct JointFrame {
  std::map<std::string, glm::vec3> joint_m;  // by bvh_eval joint name (pelvis, l_ankle, ...)
};

// Frames by their `frame` number. Returns false with a one-line message in `error` on any
// malformed input (no `frame` column, a joint missing one of its axes, a cell that is not a number).
bool ReadJointCsv(const std::string& path, std::map<int, JointFrame>& frames, std::string& error);

}  // namespace proprio::ik::io
