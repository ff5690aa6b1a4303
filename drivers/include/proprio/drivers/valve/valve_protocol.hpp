// Start-up sequences of the Valve IMU devices as data (docs/devices.md; the bytes are the ones
// libsurvive sent in the captured sessions, shared/data/hid/valve-*/*-control.txt).
// None of these devices needs a keep-alive: the IMU streams until the device is closed.
#pragma once

#include <array>
#include <cstdint>

#include "proprio/drivers/protocol.hpp"

namespace proprio::drivers::valve {

// Feature 0x04: enable the sensors / streaming mode.
inline constexpr std::array<std::uint8_t, 5> kEnableSensors{0x04, 0x00, 0x00, 0x00, 0x00};
// Feature 0x07: lightcap report verbosity (HMDs were sent 03, the wired controller 02).
inline constexpr std::array<std::uint8_t, 5> kLightcapModeHmd{0x07, 0x03, 0x00, 0x00, 0x00};
inline constexpr std::array<std::uint8_t, 5> kLightcapModeController{0x07, 0x02, 0x00, 0x00, 0x00};
// GET_FEATURE buffers: byte 0 is the report id, the size is the reply size.
inline constexpr std::array<std::uint8_t, 64> kGetRange{0x01};
inline constexpr std::array<std::uint8_t, 64> kGetConfigStart{0x10};
inline constexpr std::array<std::uint8_t, 64> kGetConfigChunk{0x11};

inline constexpr std::array<ControlStep, 5> kStartupHmd{{
    {ControlKind::send_feature, kEnableSensors, 0, "enable IMU streaming (feature 0x04)"},
    {ControlKind::send_feature, kLightcapModeHmd, 0, "set lightcap mode (feature 0x07 03)"},
    {ControlKind::get_feature, kGetRange, 0, "read IMU ranges (feature 0x01)"},
    {ControlKind::get_feature, kGetConfigStart, 0, "start config read (feature 0x10)"},
    {ControlKind::get_feature, kGetConfigChunk, 0,
     "read config chunk (feature 0x11; repeat until its length byte is 0)"},
}};

inline constexpr std::array<ControlStep, 5> kStartupController{{
    {ControlKind::send_feature, kEnableSensors, 0, "enable IMU streaming (feature 0x04)"},
    {ControlKind::send_feature, kLightcapModeController, 0, "set lightcap mode (feature 0x07 02)"},
    {ControlKind::get_feature, kGetRange, 0, "read IMU ranges (feature 0x01)"},
    {ControlKind::get_feature, kGetConfigStart, 0, "start config read (feature 0x10)"},
    {ControlKind::get_feature, kGetConfigChunk, 0,
     "read config chunk (feature 0x11; repeat until its length byte is 0)"},
}};

// Watchman receivers (28de:2101 / 2102), before anything else (docs/devices.md): the 0xff
// radio commands libsurvive sent in all three captures (*-control.txt), in its order. Then the
// range (0x01) and config (0x10, 0x11 chunks) reads, as background steps: in the captures they
// stalled (EPIPE) 8 to 264 times while the receiver fetched the data over the radio, which no
// blocking start-up should wait out. So the stream starts at once with the receivers' captured
// range reply 01 03 02 and no bias/scale (default_watchman_calibration), and the session keeps
// asking between reads, each stall retried after a bounded backoff, the whole fetch bounded in
// time (SessionOptions::background_*); the replies then reach WatchmanParser::reconfigure. A
// fetch that runs out of time, or a config the parser refuses, is logged in one line and the
// stream goes on with the defaults.
inline constexpr std::array<std::uint8_t, 19> kWatchmanRadioConfig{
    0xff, 0x96, 0x10, 0xbe, 0x5b, 0x32, 0x54, 0x11, 0xcf, 0x83, 0x75, 0x53, 0x8a, 0x08, 0x6a, 0x53, 0x58, 0xd0, 0xb1};
inline constexpr std::array<std::uint8_t, 9> kWatchmanProtocolSwitch{0xff, 0x87, 0x06, 0x01, 0x00, 0x00, 0x02, 0x00, 0x00};
inline constexpr std::array<std::uint8_t, 6> kWatchmanProtocolSwitch2{0xff, 0x87, 0x03, 0x00, 0x01, 0x00};

inline constexpr std::array<ControlStep, 6> kStartupWatchman{{
    {ControlKind::send_feature, kWatchmanRadioConfig, 0, "configure the radio (feature 0xff 0x96)"},
    {ControlKind::send_feature, kWatchmanProtocolSwitch, 0, "switch the radio protocol (feature 0xff 0x87 06)"},
    {ControlKind::send_feature, kWatchmanProtocolSwitch2, 0, "switch the radio protocol (feature 0xff 0x87 03)"},
    {ControlKind::get_feature, kGetRange, 0, "read IMU ranges (feature 0x01)", true},
    {ControlKind::get_feature, kGetConfigStart, 0, "start config read (feature 0x10)", true},
    {ControlKind::get_feature, kGetConfigChunk, 0,
     "read config chunk (feature 0x11; repeat until its length byte is 0)", true},
}};

inline constexpr std::array<DeviceProtocol, 5> kProtocols{{
    {"vive-hmd", kStartupHmd, {}, 0, 52},
    {"index-hmd", kStartupHmd, {}, 0, 52},
    {"index-controller", kStartupController, {}, 0, 52},
    {"watchman-vive-wand", kStartupWatchman, {}, 0, 0},  // 0x23: 30 B, 0x24: 59 B, 0x26: 2 B
    {"watchman-index-controller", kStartupWatchman, {}, 0, 0},
}};

}  // namespace proprio::drivers::valve
