// Positions for devices that measure none: a neck model for the head (the eyes rotate about
// a neck pivot) and an arm model for controllers (shoulder-elbow-wrist driven by the
// controller's orientation relative to the torso). Everything in the world frame (+Y up,
// -Z forward, metres). Positions produced here are marked kPosePositionInferred.
#pragma once

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "proprio/fusion/device_pose.hpp"

namespace proprio::fusion {

// Segment lengths. from_height() uses the anthropometric proportions of Drillis & Contini
// (1966) as fractions of standing height H: shoulder breadth 0.259 H, upper arm 0.186 H,
// forearm 0.146 H; eye height 0.936 H; the eyes sit about 0.043 H above and 0.046 H in front
// of the neck pivot (0.075 m / 0.08 m at 1.75 m, the usual HMD neck-model figures).
struct BodyLengths {
  float eye_height_m = 1.64f;
  float neck_to_eye_up_m = 0.075f;
  float neck_to_eye_forward_m = 0.080f;
  float shoulder_width_m = 0.45f;
  float neck_to_shoulder_down_m = 0.15f;
  float upper_arm_m = 0.325f;
  float forearm_m = 0.255f;
  float elbow_follow = 0.4f;  // fraction of the controller's rotation taken by the upper arm

  [[nodiscard]] static BodyLengths from_height(float height_m) noexcept;
};

// Neck model job. Input: head orientation; output: head (eye-centre) position and linear
// velocity = omega x lever arm. The pivot stays fixed at neck_pivot_world_m.
struct NeckModelJob {
  const BodyLengths* lengths = nullptr;
  glm::vec3 neck_pivot_world_m{0.0f};  // e.g. (0, eye_height - neck_to_eye_up, 0)
  DevicePose* head = nullptr;          // in: orientation, angular velocity; out: position

  [[nodiscard]] bool Validate() const noexcept;
  bool Run() const noexcept;
};

enum class Side { left, right };

struct ArmJoints {
  glm::vec3 shoulder_m{0.0f};
  glm::vec3 elbow_m{0.0f};
  glm::vec3 wrist_m{0.0f};
};

// Arm model job. The torso turns with the head's heading (yaw only); the shoulder hangs
// below the neck pivot; the upper arm takes elbow_follow of the controller's rotation
// relative to the torso, the forearm all of it; the controller sits at the wrist.
// Linear velocity is a finite difference against the previous output (dt_s > 0).
struct ArmModelJob {
  const BodyLengths* lengths = nullptr;
  Side side = Side::right;
  glm::vec3 neck_pivot_world_m{0.0f};
  const DevicePose* head = nullptr;  // orientation only
  float dt_s = 0.0f;                 // since the previous Run (0: velocity zeroed)
  DevicePose* controller = nullptr;  // in: orientation; out: position, linear velocity
  ArmJoints* joints = nullptr;       // optional output

  [[nodiscard]] bool Validate() const noexcept;
  bool Run() const noexcept;
};

// Heading-only part of an orientation (rotation about world +Y), for the torso.
[[nodiscard]] glm::quat yaw_only(const glm::quat& q_world) noexcept;

}  // namespace proprio::fusion
