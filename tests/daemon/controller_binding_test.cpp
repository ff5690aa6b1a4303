// Per-device input bindings: the PS Move teleports with its Move button (either half-frame
// bit), stick controllers with the stick pushed forward, held, and let go.
#include <gtest/gtest.h>

#include "proprio/daemon/controller_binding.hpp"
#include "proprio/drivers/sony/psmove_layout.hpp"
#include "proprio/drivers/valve/watchman.hpp"

namespace {

using proprio::daemon::BindingFor;
using proprio::daemon::ControllerInputMapper;
using proprio::drivers::InputState;
namespace mv = proprio::drivers::sony::psmove;
namespace vv = proprio::drivers::valve;

InputState input(std::uint32_t buttons, float x = 0.0f, float y = 0.0f) {
  InputState in;
  in.buttons = buttons;
  in.axes[0] = x;
  in.axes[1] = y;
  in.valid = true;
  return in;
}

TEST(ControllerBinding, PsMoveTeleportsWhileTheMoveButtonIsHeld) {
  ControllerInputMapper m;
  m.bind(BindingFor("psmove-zcm1"));
  EXPECT_FALSE(m.map(input(0)).teleport_pressed);
  EXPECT_TRUE(m.map(input(mv::kButtonMoveF1)).teleport_pressed);
  EXPECT_TRUE(m.map(input(mv::kButtonMoveF2)).teleport_pressed);
  EXPECT_FALSE(m.map(input(mv::kButtonPs | mv::kButtonTriggerF1)).teleport_pressed);  // other buttons
  EXPECT_FALSE(m.map(input(0, 0.0f, 1.0f)).teleport_pressed);  // no stick gesture on a Move
}

TEST(ControllerBinding, StickForwardStartsHoldingDeflectedAimsCentredConfirms) {
  for (const char* name : {"joycon-left", "joycon-right", "index-controller"}) {
    ControllerInputMapper m;
    m.bind(BindingFor(name));
    EXPECT_FALSE(m.map(input(0, 0.9f, 0.1f)).teleport_pressed) << name;   // sideways does not start it
    EXPECT_FALSE(m.map(input(0, 0.0f, 0.6f)).teleport_pressed) << name;   // not far enough
    EXPECT_TRUE(m.map(input(0, 0.1f, 0.9f)).teleport_pressed) << name;    // forward
    const auto steer = m.map(input(0, 0.8f, 0.0f));                        // steering the facing keeps it
    EXPECT_TRUE(steer.teleport_pressed) << name;
    EXPECT_FLOAT_EQ(steer.thumbstick.x, 0.8f);
    EXPECT_FALSE(m.map(input(0, 0.2f, 0.0f)).teleport_pressed) << name;   // sprung back: confirm
    EXPECT_FALSE(m.map(input(0, 0.8f, 0.0f)).teleport_pressed) << name;   // needs forward again
  }
}

// The Vive wand has a trackpad, no stick: its click (held) aims, the thumb's place on the pad
// is the facing, and letting go jumps.
TEST(ControllerBinding, ViveWandTeleportsWhileTheTrackpadIsPressed) {
  ControllerInputMapper m;
  m.bind(BindingFor("watchman-vive-wand"));
  InputState pad = input(vv::kWatchmanTrackpadTouch);
  pad.axes[4] = -0.6f;
  pad.axes[5] = 0.3f;
  const auto touched = m.map(pad);
  EXPECT_FALSE(touched.teleport_pressed) << "a thumb resting on the pad does not aim";
  EXPECT_FLOAT_EQ(touched.thumbstick.x, -0.6f) << "the trackpad is the facing stick";
  EXPECT_FLOAT_EQ(touched.thumbstick.y, 0.3f);
  pad.buttons |= vv::kWatchmanThumbClick;
  EXPECT_TRUE(m.map(pad).teleport_pressed);
  pad.buttons = vv::kWatchmanTrigger | vv::kWatchmanGripOrA;
  EXPECT_FALSE(m.map(pad).teleport_pressed) << "other buttons do not aim";
  EXPECT_FALSE(m.map(input(0, 0.1f, 0.9f)).teleport_pressed) << "and there is no stick gesture";
}

TEST(ControllerBinding, ADeviceWithoutInputLetsGo) {
  ControllerInputMapper m;
  m.bind(BindingFor("psmove-zcm2"));
  EXPECT_TRUE(m.map(input(mv::kButtonMoveF2)).teleport_pressed);
  EXPECT_FALSE(m.map(InputState{}).teleport_pressed);
}

}  // namespace
