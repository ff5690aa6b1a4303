// Internal: a BvhClip moved into bvh_eval.py's canonical frame, with its ground truth.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>

#include "proprio/drivers/fake/bvh_motion.hpp"

namespace proprio::drivers::fake::detail {

struct CanonicalClip {
  double frame_time_s = 0.0;
  std::vector<glm::dvec3> joints;       // frames x 17 canonical joints, metres
  std::vector<glm::dquat> head_q;       // device orientations R(t) R(0)^T, w >= 0
  std::vector<glm::dquat> left_q;
  std::vector<glm::dquat> right_q;
  std::vector<Posture> labels;          // ground-truth posture per frame
  BvhCalibration calib;
};

[[nodiscard]] std::optional<CanonicalClip> canonicalize(const BvhClip& clip, BvhPositionMode mode,
                                                        std::string& error);

// bvh_eval.py's per-frame labels (priority step > crouch > lean > stand) from the joints.
[[nodiscard]] std::vector<Posture> posture_labels(const std::vector<glm::dvec3>& joints, double fps);

}  // namespace proprio::drivers::fake::detail
