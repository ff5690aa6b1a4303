// The headset -> skull-base (head joint) chain and the stature a headset height implies.
//
// headset origin -> eyes' midpoint: per device (the pose's origin is not always the eyes);
// eyes -> skull base: from the body's own proportions (skeleton.hpp), so it scales with
// stature; eyes -> crown: eye height is kEyeOverStature of stature. Headset frame as the
// OpenVR/OpenXR head: x right, y up, -z the gaze.
#pragma once

#include <cstdint>

#include <glm/vec3.hpp>

#include "proprio/core/pose.hpp"
#include "proprio/ik/skeleton.hpp"

namespace proprio::ik {

enum class HeadsetOrigin : std::uint8_t {
  // The pose is the eyes' midpoint: what propriod publishes for every headset (the fake
  // rig's truth and the fusion neck model both give the eye centre) and OpenVR's head pose.
  eye_midpoint,
  // A Lighthouse headset's tracking reference (what raw Lighthouse tracking solves for):
  // its config places the head (eye) frame behind the reference's origin, i.e. the
  // origin sits this far in front of the eyes. propriod never selects these: its head pose
  // is the eye centre whatever the headset (above), so an Index or Vive on it is
  // eye_midpoint too. They are for a caller handing the solver a raw tracking-reference
  // pose, and the calibration tests use them to show the stature stays right then.
  valve_index,  // config "head": position z = -0.01092 m, plus_z = -z  -> 1.09 cm
  htc_vive,     // config "trackref_from_head": translation z = -0.02163 m -> 2.16 cm
};

struct HeadOffset {
  glm::vec3 eyes_in_device_m{0.0f};  // the eyes' midpoint in the headset frame
  // Mocap replays: the tracked point is the head joint plus a known fixed offset, and no
  // eyes are modelled (HeadJointAt).
  bool fixed_head_joint = false;
  glm::vec3 head_joint_in_device_m{0.0f};  // only with fixed_head_joint
};

[[nodiscard]] HeadOffset OffsetFor(HeadsetOrigin origin) noexcept;

// A tracked point at a fixed offset from the head joint (the bvh_eval export's hmd_offset_m).
[[nodiscard]] HeadOffset HeadJointAt(const glm::vec3& head_joint_in_device_m) noexcept;

// The skull-base joint in the headset frame for this body: the device's eye offset plus the
// body's eyes -> skull base (down and back, both in proportion to stature).
[[nodiscard]] glm::vec3 HeadJointInDevice(const HeadOffset& offset, const BodyDimensions& body) noexcept;

// Stature of an upright user wearing the headset at this pose: eye height / kEyeOverStature
// (head-joint height / kHeadJointOverStature for a fixed head joint). Independent of the
// body currently modelled, so a calibration is right the first time.
[[nodiscard]] float StatureFromHeadset(const Pose& T_world_device, const HeadOffset& offset) noexcept;

}  // namespace proprio::ik
