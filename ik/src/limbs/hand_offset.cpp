#include "proprio/ik/hand_offset.hpp"

#include <cmath>

#include "proprio/ik/bone_frames.hpp"

namespace proprio::ik {

namespace {

// A hand closed on a handle: the wrist joint sits this far from the centre of the finger
// tube, back along the forearm (about half a palm's length: palm length ~0.10 m for a
// 50th-percentile adult hand, Drillis-Contini hand length 0.108 H).
constexpr float kGripToWrist_m = 0.05f;

HandOffset FromGrip(const glm::vec3& grip_in_device_m, const glm::vec3& forearm_in_device) noexcept {
  HandOffset o;
  o.forearm_in_device = glm::normalize(forearm_in_device);
  o.wrist_in_device_m = grip_in_device_m + kGripToWrist_m * o.forearm_in_device;
  return o;
}

// A handle that points with its own axis (Move, Joy-Con), held with a neutral grip: the
// forearm leaves the wrist back along the handle and below it, since a fist's tube is
// oblique to the forearm.
HandOffset HeldLikeATorch(const glm::vec3& grip_in_device_m, float forearm_below_axis_rad) noexcept {
  return FromGrip(grip_in_device_m, {0.0f, -std::sin(forearm_below_axis_rad), std::cos(forearm_below_axis_rad)});
}

}  // namespace

HandOffset OffsetFor(ControllerModel model) noexcept {
  HandOffset o;
  switch (model) {
    case ControllerModel::wrist_marker:
      // Relaxed stand at the reference frame: the forearm goes up from the wrist, and (the
      // elbows slightly bent, at the sides) back and a little inwards. Median over the 13
      // shared clips' reference frames: inwards 0.12, up 0.90, back 0.37 (per-clip spread
      // +-0.2), a population prior rather than a per-clip value.
      o.wrist_in_device_m = {0.0f, 0.0f, 0.0f};
      o.forearm_in_device = glm::normalize(glm::vec3(-0.12f, 0.90f, 0.37f));
      break;
    case ControllerModel::valve_index:
      // Monado's Index grip pose (src/xrt/auxiliary/vive/vive_poses.c, INDEX_GRIP_POSE) is
      // the finger tube's centre, 0.13 m behind and 0.015 m below the tracked origin; its aim
      // pose is pitched -40 deg about x from the device frame, so the forearm leaves the
      // grip tilted 40 deg from the device's back axis.
      o = FromGrip({0.0f, -0.015f, 0.13f}, {0.0f, 0.64f, 0.77f});
      break;
    case ControllerModel::oculus_touch:
      // No driver (kept as the default for an unknown controller). Figures as for the Index.
      o.wrist_in_device_m = {0.0f, -0.03f, 0.12f};
      o.forearm_in_device = {0.0f, 0.64f, 0.77f};
      break;
    case ControllerModel::vive_wand:
      // No decoded stream yet (the watchman radio reports); a longer handle than the Index.
      o.wrist_in_device_m = {0.0f, -0.06f, 0.15f};
      o.forearm_in_device = {0.0f, 0.5f, 0.87f};
      break;
    case ControllerModel::ps_move:
      // Tracked point: the sphere's centre (what a camera sees; 45 mm sphere). Monado's psmv
      // driver puts the sphere 0.09 m from the IMU along the handle and its grip pose at the
      // IMU (the body centre, no translation), so the finger tube is centred 0.09 m back
      // from the sphere. The Move points with its sphere; the forearm ~30 deg below it.
      o = HeldLikeATorch({0.0f, 0.0f, 0.09f}, 0.52f);
      break;
    case ControllerModel::joycon:
      // Held upright in one fist like a remote (102 x 36 x 28 mm, Nintendo's figures), the
      // stick at the top under the thumb: the whole shell is the handle, so the finger tube
      // is centred on the tracked point (the IMU; no optical tracking).
      o = HeldLikeATorch({0.0f, 0.0f, 0.0f}, 0.52f);
      break;
  }
  return o;
}

std::optional<ControllerModel> ControllerModelFor(std::string_view parser_name) noexcept {
  if (parser_name == "index-controller" || parser_name == "watchman-index-controller") return ControllerModel::valve_index;
  if (parser_name == "watchman-vive-wand") return ControllerModel::vive_wand;
  if (parser_name == "psmove-zcm1" || parser_name == "psmove-zcm2") return ControllerModel::ps_move;
  if (parser_name == "joycon-left" || parser_name == "joycon-right") return ControllerModel::joycon;
  return std::nullopt;  // not a hand controller (a headset, a gamepad)
}

HandOffset Mirrored(const HandOffset& r) noexcept {
  HandOffset l = r;
  l.wrist_in_device_m.x = -r.wrist_in_device_m.x;
  l.forearm_in_device.x = -r.forearm_in_device.x;
  return l;
}

glm::vec3 WristFromDevice(const Pose& T_world_device, const HandOffset& o) noexcept {
  return T_world_device.transform_point(o.wrist_in_device_m);
}

glm::vec3 ForearmDirection(const Pose& T_world_device, const HandOffset& o) noexcept {
  return SafeNormalize(T_world_device.orientation * o.forearm_in_device, glm::vec3(0.0f, 1.0f, 0.0f));
}

}  // namespace proprio::ik
