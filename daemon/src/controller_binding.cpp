#include "proprio/daemon/controller_binding.hpp"

#include <cmath>

#include "proprio/drivers/sony/psmove_layout.hpp"
#include "proprio/drivers/valve/watchman.hpp"

namespace proprio::daemon {

ControllerBinding BindingFor(std::string_view parser_name) noexcept {
  ControllerBinding b;
  if (parser_name == "psmove-zcm1" || parser_name == "psmove-zcm2") {
    b.teleport = TeleportGesture::button;
    b.teleport_buttons = drivers::sony::psmove::kButtonMove;
  }
  if (parser_name == "watchman-vive-wand") {
    b.teleport = TeleportGesture::button;
    b.teleport_buttons = drivers::valve::kWatchmanThumbClick;  // the trackpad's click
    b.stick_axis = 4;                                          // the trackpad as the facing stick
  }
  return b;  // Joy-Con, Index controller and the rest: the stick gesture
}

void ControllerInputMapper::bind(const ControllerBinding& binding) noexcept {
  binding_ = binding;
  aiming_ = false;
}

ik::ControllerInput ControllerInputMapper::map(const drivers::InputState& input) noexcept {
  ik::ControllerInput c;
  if (!input.valid) {
    aiming_ = false;  // a device that stops reporting input lets go
    return c;
  }
  const std::size_t k = binding_.stick_axis + 1u < input.axes.size() ? binding_.stick_axis : 0u;
  c.thumbstick = {input.axes[k], input.axes[k + 1]};
  c.trigger = input.axes[2];
  switch (binding_.teleport) {
    case TeleportGesture::none:
      aiming_ = false;
      break;
    case TeleportGesture::button:
      aiming_ = (input.buttons & binding_.teleport_buttons) != 0;
      break;
    case TeleportGesture::stick_forward: {
      const glm::vec2 s = c.thumbstick;
      const float r = std::isfinite(s.x) && std::isfinite(s.y) ? std::hypot(s.x, s.y) : 0.0f;
      if (!aiming_) aiming_ = s.y >= kStickStart && std::abs(s.x) <= s.y;
      else aiming_ = r >= kStickHold;
      break;
    }
  }
  c.teleport_pressed = aiming_;
  return c;
}

}  // namespace proprio::daemon
