// Razer Hydra start-up as data (docs/devices.md, after Monado): a 91-byte feature report with
// report id 0 on interface 1 switches the base to motion mode. Monado re-sends it if no data
// arrives within about a second; that retry belongs to the session, not to a keep-alive.
#pragma once

#include <array>
#include <cstdint>

#include "proprio/drivers/protocol.hpp"

namespace proprio::drivers::razer {

// Byte 0 = report id 0; 01 at byte 6, 04 at 8, 03 at 9, 06 at 89 (gamepad mode: 00 at 9, 05 at 89).
inline constexpr std::array<std::uint8_t, 91> kMotionMode = [] {
  std::array<std::uint8_t, 91> b{};
  b[6] = 0x01;
  b[8] = 0x04;
  b[9] = 0x03;
  b[89] = 0x06;
  return b;
}();
inline constexpr std::array<std::uint8_t, 91> kGamepadMode = [] {
  std::array<std::uint8_t, 91> b{};
  b[6] = 0x01;
  b[8] = 0x04;
  b[9] = 0x00;
  b[89] = 0x05;
  return b;
}();

inline constexpr std::array<ControlStep, 1> kStartup{{
    {ControlKind::send_feature, kMotionMode, 0, "switch the base to motion mode (feature 0, 91 bytes, interface 1)"},
}};

inline constexpr DeviceProtocol kProtocol{"hydra", kStartup, {}, 0, 52};

}  // namespace proprio::drivers::razer
