#include "proprio/ik/hand_offset.hpp"

#include "proprio/ik/bone_frames.hpp"

namespace proprio::ik {

HandOffset OffsetFor(ControllerModel model) noexcept {
  HandOffset o;
  switch (model) {
    case ControllerModel::wrist_marker:
      // Relaxed stand at the reference frame: the forearm goes up from the wrist, and (the
      // elbows slightly bent, at the sides) back and a little inwards. Median over the 13
      // shared clips' reference frames: inwards 0.12, up 0.90, back 0.37 (per-clip spread
      // +-0.2), a population prior rather than a per-clip value.
      o.wrist_in_device_m = {0.0f, 0.0f, 0.0f};
      o.palm_in_device_m = {0.0f, -0.07f, 0.0f};
      o.forearm_in_device = glm::normalize(glm::vec3(-0.12f, 0.90f, 0.37f));
      break;
    case ControllerModel::valve_index:
      o.wrist_in_device_m = {0.0f, -0.015f, 0.13f};
      o.palm_in_device_m = {0.0f, -0.03f, 0.07f};
      o.forearm_in_device = {0.0f, 0.64f, 0.77f};
      break;
    case ControllerModel::oculus_touch:
      o.wrist_in_device_m = {0.0f, -0.03f, 0.12f};
      o.palm_in_device_m = {0.0f, -0.035f, 0.06f};
      o.forearm_in_device = {0.0f, 0.64f, 0.77f};
      break;
    case ControllerModel::vive_wand:
      o.wrist_in_device_m = {0.0f, -0.06f, 0.15f};
      o.palm_in_device_m = {0.0f, -0.04f, 0.10f};
      o.forearm_in_device = {0.0f, 0.5f, 0.87f};
      break;
  }
  return o;
}

HandOffset Mirrored(const HandOffset& r) noexcept {
  HandOffset l = r;
  l.wrist_in_device_m.x = -r.wrist_in_device_m.x;
  l.palm_in_device_m.x = -r.palm_in_device_m.x;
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
