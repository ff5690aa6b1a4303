// Analysis only: hand the solver the true value of one of its own estimates for a frame
// (the pelvis heading and position, the ankles), so docs/body.md can say what each estimate costs.
// `proprio solve --oracle` reads it from the ground truth; the daemon never sets one.
#pragma once

#include <array>

#include <glm/vec3.hpp>

namespace proprio::ik {

struct BodyOracle {
  bool heading = false;    // replace the pelvis heading (yaw about +Y, 0 = facing -Z)
  bool pelvis_xz = false;  // replace the pelvis's horizontal position ...
  bool pelvis_y = false;   // ... and/or its height, before the spine and legs are solved (the
                           // head stays exact: a pelvis beyond the trunk's reach slides towards it)
  bool ankles_xz = false;  // replace both ankle joints' horizontal positions ...
  bool ankles_y = false;   // ... and/or heights, as the legs' IK targets (the stepper keeps its own feet)
  float heading_rad = 0.0f;
  glm::vec3 pelvis_m{0.0f};                // world
  std::array<glm::vec3, 2> ankle_m{};      // world, 0 = left
};

}  // namespace proprio::ik
