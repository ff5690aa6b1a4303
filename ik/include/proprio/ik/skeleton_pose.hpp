// Fills BodyOutput joint orientations from solved joint positions (shared by solvers).
#pragma once

#include <array>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "proprio/ik/body_io.hpp"

namespace proprio::ik {

// Rest (T-pose) direction from a bone to its child, in the body's heading frame
// (x right, y up, -z forward): spine up, left arm -x, right arm +x, legs down, toes forward.
[[nodiscard]] glm::vec3 RestDirection(Bone b) noexcept;

// Sets joints_world[i].position_m = positions[i] and each orientation to the shortest arc
// from the rest direction to the direction of the bone's child (end bones copy their
// parent, head and hands are overwritten by the caller when tracked).
void WriteJointPoses(const std::array<glm::vec3, kBoneCount>& positions,
                     const glm::quat& q_heading, BodyOutput& out) noexcept;

}  // namespace proprio::ik
