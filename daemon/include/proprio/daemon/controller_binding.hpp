// Which of a controller's inputs mean what to the body solver, per device: the thumbstick,
// the trigger and the teleport gesture (ik::ControllerInput), read from the InputState the
// device's parser fills. What each supported controller gets, and why:
//   PS Move (psmove-zcm1/zcm2): the Move button, the big one under the thumb (no stick; the
//     facing after the jump stays the head's). Its parser fills buttons and the trigger.
//   Joy-Con (joycon-left/right): push the stick forward and hold; steer it to choose the
//     facing; let it spring back to confirm. Its parser fills buttons and the stick.
//   Index controller over its radio receiver (watchman-index-controller): the same stick
//     gesture; its parser fills the stick on axes[0..1] (drivers/valve/watchman.hpp). On the
//     cable (index-controller) the 0x20 report carries only the IMU (the buttons come on
//     EP 0x84, not decoded yet), so no teleport can come from it until that report is read.
//   Vive wand (watchman-vive-wand): no stick; press the trackpad and hold to aim, with the
//     thumb's place on it (axes[4..5]) as the facing after the jump, release to jump, as
//     SteamVR's default wand binding teleports on the trackpad.
#pragma once

#include <cstdint>
#include <string_view>

#include "proprio/drivers/parser.hpp"
#include "proprio/ik/body_io.hpp"
#include "proprio/ik/teleport.hpp"

namespace proprio::daemon {

enum class TeleportGesture : std::uint8_t {
  none,           // this device cannot teleport
  button,         // held while aiming, released to confirm
  stick_forward,  // stick pushed forward starts it, held deflected aims, centred confirms
};

struct ControllerBinding {
  TeleportGesture teleport = TeleportGesture::stick_forward;
  std::uint32_t teleport_buttons = 0;  // for `button`: any of these bits (parser layout)
  std::uint8_t stick_axis = 0;  // the facing stick is axes[stick_axis], axes[stick_axis + 1]
};

// The binding for a device by its parser name (DeviceIdentity::name). A device we know no
// layout for gets the stick gesture (harmless without a stick).
[[nodiscard]] ControllerBinding BindingFor(std::string_view parser_name) noexcept;

// Stick gesture thresholds: a push starts the aim when its forward (+y) part is at least 0.7
// and at least its sideways part (so within +-45 deg of +y); the aim holds while the stick
// stays outside the teleport's own facing dead zone (TeleportParams::stick_dead_zone, the
// one source: propriod runs the solver with the default TeleportParams), so the last aiming
// frame still picks a facing, and ends when it springs back inside it.
inline constexpr float kStickStart = 0.7f;
inline constexpr float kStickHold = ik::TeleportParams{}.stick_dead_zone;
static_assert(kStickHold < kStickStart, "a push that starts the aim must also hold it");

// One hand's input state -> the solver's ControllerInput. Keeps the gesture's state between
// frames; no allocation.
class ControllerInputMapper {
 public:
  void bind(const ControllerBinding& binding) noexcept;
  [[nodiscard]] ik::ControllerInput map(const drivers::InputState& input) noexcept;

 private:
  ControllerBinding binding_{};
  bool aiming_ = false;
};

}  // namespace proprio::daemon
