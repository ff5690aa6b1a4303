// Joy-Con start-up as data: output report 0x01 {report id, packet counter 0..F, 8 rumble bytes,
// subcommand id, args} (bluetooth_hid_notes.md). The bytes are the ones the console sent in the
// captured session (shared/data/hid/nintendo-joycon/left-uart-output-0x01-subcommands.hex),
// with neutral rumble 00 01 40 40 00 01 40 40. A session rewrites byte 1 with its own counter.
// Joy-Cons need no keep-alive in full mode; they keep pushing 0x30 every 15 ms.
#pragma once

#include <array>
#include <cstdint>

#include "proprio/drivers/protocol.hpp"

namespace proprio::drivers::nintendo {

inline constexpr std::array<std::uint8_t, 12> kSetFullReportMode{0x01, 0x00, 0x00, 0x01, 0x40, 0x40,
                                                                 0x00, 0x01, 0x40, 0x40, 0x03, 0x30};
inline constexpr std::array<std::uint8_t, 12> kEnableImu{0x01, 0x01, 0x00, 0x01, 0x40, 0x40,
                                                         0x00, 0x01, 0x40, 0x40, 0x40, 0x01};
inline constexpr std::array<std::uint8_t, 12> kEnableVibration{0x01, 0x02, 0x00, 0x01, 0x40, 0x40,
                                                               0x00, 0x01, 0x40, 0x40, 0x48, 0x01};
// Subcommand 0x10 SPI read {address u32 LE, length}: 24 bytes of factory IMU calibration at 0x6020.
inline constexpr std::array<std::uint8_t, 16> kReadImuFactoryCal{0x01, 0x03, 0x00, 0x01, 0x40, 0x40, 0x00, 0x01,
                                                                 0x40, 0x40, 0x10, 0x20, 0x60, 0x00, 0x00, 0x18};

inline constexpr std::array<ControlStep, 7> kStartup{{
    {ControlKind::write_output, kSetFullReportMode, 0, "set standard full report mode (subcommand 0x03 0x30)"},
    {ControlKind::wait_ms, {}, 50, "let the mode switch settle (reply 0x21 arrives)"},
    {ControlKind::write_output, kEnableImu, 0, "enable the IMU (subcommand 0x40 0x01)"},
    {ControlKind::wait_ms, {}, 50, "wait for the 0x21 ACK"},
    {ControlKind::write_output, kEnableVibration, 0, "enable vibration (subcommand 0x48 0x01)"},
    {ControlKind::wait_ms, {}, 50, "wait for the 0x21 ACK"},
    {ControlKind::write_output, kReadImuFactoryCal, 0, "read factory IMU calibration (SPI 0x6020, 24 bytes)"},
}};

inline constexpr std::array<DeviceProtocol, 2> kProtocols{{
    {"joycon-left", kStartup, {}, 0, 49},
    {"joycon-right", kStartup, {}, 0, 49},
}};

}  // namespace proprio::drivers::nintendo
