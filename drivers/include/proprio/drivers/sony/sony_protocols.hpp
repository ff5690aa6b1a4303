// Start-up and keep-alive sequences of the Sony devices, as data (see protocol.hpp).
// Sources: Linux hid-playstation.c (DS4/DualSense), Monado psmv_driver.c and psmoveapi
// (Move), Monado psvr_device.c and PSVRFramework wiki (PS VR); docs/devices.md.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "proprio/drivers/protocol.hpp"
#include "proprio/drivers/sony/ds4_parser.hpp"
#include "proprio/drivers/sony/ds_calibration.hpp"
#include "proprio/drivers/sony/dualsense_parser.hpp"
#include "proprio/drivers/sony/psmove_calibration.hpp"
#include "proprio/drivers/sony/psmove_layout.hpp"
#include "proprio/drivers/sony/psvr_parser.hpp"

namespace proprio::drivers::sony::protocols {

// A GET_FEATURE request buffer: report id first, sized for the whole reply.
template <std::size_t N>
constexpr std::array<std::uint8_t, N> feature_request(std::uint8_t id) noexcept {
  std::array<std::uint8_t, N> a{};
  a[0] = id;
  return a;
}

// --- DualShock 4 ---------------------------------------------------------------------
inline constexpr auto kDs4CalibrationUsb = feature_request<kDs4CalibrationUsbSize>(kDs4CalibrationUsbId);
inline constexpr auto kDs4CalibrationBt = feature_request<kDs4CalibrationBtSize>(kDs4CalibrationBtId);
inline constexpr auto kDs4Firmware = feature_request<49>(0xA3);

inline constexpr std::array kDs4UsbStartup{
    ControlStep{ControlKind::get_feature, kDs4CalibrationUsb, 0,
                "read IMU calibration (feature 0x02); retry on failure, Steam may race it"},
    ControlStep{ControlKind::get_feature, kDs4Firmware, 0, "read firmware/hardware version (feature 0xA3)"},
};
inline constexpr std::array kDs4BtStartup{
    ControlStep{ControlKind::get_feature, kDs4CalibrationBt, 0,
                "read IMU calibration (feature 0x05); also switches the pad to full 0x11 reports"},
};

// --- DualSense -----------------------------------------------------------------------
inline constexpr auto kDualSenseCalibration = feature_request<kDualSenseCalibrationSize>(kDualSenseCalibrationId);
inline constexpr auto kDualSenseFirmware = feature_request<64>(0x20);

inline constexpr std::array kDualSenseUsbStartup{
    ControlStep{ControlKind::get_feature, kDualSenseCalibration, 0, "read IMU calibration (feature 0x05)"},
    ControlStep{ControlKind::get_feature, kDualSenseFirmware, 0, "read firmware/hardware version (feature 0x20)"},
};
inline constexpr std::array kDualSenseBtStartup{
    ControlStep{ControlKind::get_feature, kDualSenseCalibration, 0,
                "read IMU calibration (feature 0x05); also switches the pad to full 0x31 reports"},
};

// --- PlayStation Move ----------------------------------------------------------------
inline constexpr auto kPsMoveCalibrationBlock = feature_request<kPsMoveCalibrationBlockSize>(kPsMoveCalibrationId);

// SetLEDs 0x06: 06 00 r g b 00 rumble, padded to 49 B. The sphere goes dark unless this is
// re-sent: Monado every 1 s, psmoveapi at most every 4 s. Dim blue means "proprio has it".
inline constexpr std::array<std::uint8_t, 49> kPsMoveLeds = [] {
  std::array<std::uint8_t, 49> a{};
  a[0] = 0x06;
  a[4] = 0x40;  // blue
  return a;
}();
inline constexpr std::uint32_t kPsMoveKeepalivePeriodMs = 1000;

inline constexpr std::array kPsMoveZcm1Startup{
    ControlStep{ControlKind::get_feature, kPsMoveCalibrationBlock, 0, "read IMU calibration block 1 of 3 (feature 0x10)"},
    ControlStep{ControlKind::get_feature, kPsMoveCalibrationBlock, 0, "read IMU calibration block 2 of 3 (feature 0x10)"},
    ControlStep{ControlKind::get_feature, kPsMoveCalibrationBlock, 0, "read IMU calibration block 3 of 3 (feature 0x10)"},
    ControlStep{ControlKind::write_output, kPsMoveLeds, 0, "light the sphere (output 0x06)"},
};
inline constexpr std::array kPsMoveZcm2Startup{
    ControlStep{ControlKind::get_feature, kPsMoveCalibrationBlock, 0, "read IMU calibration block 1 of 2 (feature 0x10)"},
    ControlStep{ControlKind::get_feature, kPsMoveCalibrationBlock, 0, "read IMU calibration block 2 of 2 (feature 0x10)"},
    ControlStep{ControlKind::write_output, kPsMoveLeds, 0, "light the sphere (output 0x06)"},
};
inline constexpr std::array kPsMoveKeepalive{
    ControlStep{ControlKind::write_output, kPsMoveLeds, 0, "refresh the sphere LED before it times out (output 0x06)"},
};

// --- PlayStation VR (control interface 5; the IMU streams on interface 4) ------------
inline constexpr std::array<std::uint8_t, 8> kPsvrPowerOn{0x17, 0x00, 0xAA, 0x04, 0x01, 0x00, 0x00, 0x00};
inline constexpr std::array<std::uint8_t, 8> kPsvrVrModeOn{0x23, 0x00, 0xAA, 0x04, 0x01, 0x00, 0x00, 0x00};
template <std::uint8_t Page>
inline constexpr std::array<std::uint8_t, 12> kPsvrCalibrationPageRequest{0x81, 0x00, 0xAA, 0x08, 0x86, Page,
                                                                           0x00, 0x00, 0x00, 0x00, 0x00, 0x00};

inline constexpr std::array kPsvrStartup{
    ControlStep{ControlKind::write_output, kPsvrPowerOn, 0, "power the headset on (control report 0x17)"},
    ControlStep{ControlKind::write_output, kPsvrVrModeOn, 0, "enter VR mode (control report 0x23)"},
    ControlStep{ControlKind::write_output, kPsvrCalibrationPageRequest<0>, 0, "request IMU calibration page 0 (reply 0x86)"},
    ControlStep{ControlKind::write_output, kPsvrCalibrationPageRequest<1>, 0, "request IMU calibration page 1 (reply 0x86)"},
    ControlStep{ControlKind::write_output, kPsvrCalibrationPageRequest<2>, 0, "request IMU calibration page 2 (reply 0x86)"},
    ControlStep{ControlKind::write_output, kPsvrCalibrationPageRequest<3>, 0, "request IMU calibration page 3 (reply 0x86)"},
    ControlStep{ControlKind::write_output, kPsvrCalibrationPageRequest<4>, 0, "request IMU calibration page 4 (reply 0x86)"},
};

// --- The table -----------------------------------------------------------------------
inline constexpr std::array kSonyProtocols{
    DeviceProtocol{"ds4-usb", kDs4UsbStartup, {}, 0, static_cast<std::uint32_t>(ds4::kUsbReportSize)},
    DeviceProtocol{"ds4-bt", kDs4BtStartup, {}, 0, static_cast<std::uint32_t>(ds4::kBtReportSize)},
    DeviceProtocol{"dualsense-usb", kDualSenseUsbStartup, {}, 0, static_cast<std::uint32_t>(dualsense::kUsbReportSize)},
    DeviceProtocol{"dualsense-bt", kDualSenseBtStartup, {}, 0, static_cast<std::uint32_t>(dualsense::kBtReportSize)},
    DeviceProtocol{"psmove-zcm1", kPsMoveZcm1Startup, kPsMoveKeepalive, kPsMoveKeepalivePeriodMs,
                   static_cast<std::uint32_t>(psmove::kInputReportSize)},
    DeviceProtocol{"psmove-zcm2", kPsMoveZcm2Startup, kPsMoveKeepalive, kPsMoveKeepalivePeriodMs,
                   static_cast<std::uint32_t>(psmove::kInputReportSize)},
    DeviceProtocol{"psvr", kPsvrStartup, {}, 0, static_cast<std::uint32_t>(psvr::kSensorReportSize)},
};

}  // namespace proprio::drivers::sony::protocols
