// DualShock 4 (054c:05c4 / 09cc) input reports, USB and Bluetooth.
// Layout (Linux hid-playstation.c struct dualshock4_input_report_common; docs/devices.md):
//   USB: id 0x01, 64 B, common block at 1.
//   BT:  id 0x11, 78 B, common block at 3, CRC32 (seed 0xA1 + bytes 0..73) LE at 74..77.
//        id 0x01, 10 B: the minimal report sent until feature 0x05 is read; inputs, no IMU.
//   Common block (offset from its start): 0 lx, 1 ly, 2 rx, 3 ry (u8), 4..6 buttons,
//   7 L2, 8 R2 (u8), 9..10 sensor timestamp u16 (16/3 us), 11 temperature,
//   12..17 gyro int16 x,y,z (pitch, yaw, roll), 18..23 accel int16 x,y,z, 29 status
//   (battery 0..10 in the low nibble, bit 4 cable).
// One IMU sample per report at 250 Hz (USB; BT at the poll rate the host sets, 4 ms).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "proprio/drivers/sony/ds_parser_base.hpp"

namespace proprio::drivers::sony {

namespace ds4 {
inline constexpr std::uint8_t kUsbReportId = 0x01;
inline constexpr std::size_t kUsbReportSize = 64;
inline constexpr std::size_t kUsbCommonOffset = 1;
inline constexpr std::uint8_t kBtReportId = 0x11;
inline constexpr std::size_t kBtReportSize = 78;
inline constexpr std::size_t kBtCommonOffset = 3;
inline constexpr std::uint8_t kBtMinimalReportId = 0x01;
inline constexpr std::size_t kBtMinimalReportSize = 10;

// Offsets inside the common block.
inline constexpr std::size_t kSticks = 0;       // lx, ly, rx, ry
inline constexpr std::size_t kButtons = 4;      // 3 bytes
inline constexpr std::size_t kTriggers = 7;     // L2, R2
inline constexpr std::size_t kTimestamp = 9;    // u16
inline constexpr std::size_t kGyro = 12;        // int16 x3
inline constexpr std::size_t kAccel = 18;       // int16 x3
inline constexpr std::size_t kStatus = 29;
inline constexpr std::size_t kCommonSize = 32;

// The timestamp counts 16/3 us per tick and wraps every ~349.5 ms.
inline constexpr TickPeriod kTickPeriod{16'000, 3};
inline constexpr unsigned kTimestampBits = 16;
// buttons[2] bits 2..7 count reports (6 bits).
inline constexpr unsigned kCounterBits = 6;
}  // namespace ds4

// InputState for both DS4 and DualSense:
//   buttons = buttons[0] | buttons[1] << 8 | buttons[2] << 16 of the report (hat in bits 0..3,
//   square/cross/circle/triangle bits 4..7, L1 R1 L2 R2 share/create options L3 R3 bits 8..15,
//   PS bit 16, touchpad click bit 17; DS4 bits 18..23 are the report counter, cleared here).
//   axes: 0/1 left stick x/y, 2 R2, 3 L2, 4/5 right stick x/y; sticks -1..1 (y down positive,
//   as HID reports it), triggers 0..1.
class Ds4Parser final : public DsParserBase {
 public:
  // Calibration: the DS4 reads feature 0x02 (USB) / 0x05 (BT) at start-up; until one is
  // given (here, or as a report through parse()), the kernel's fallback scale is used.
  explicit Ds4Parser(SonyBus bus) noexcept;
  Ds4Parser(SonyBus bus, const DsImuCalibration& calibration) noexcept;

  ParseError parse(std::span<const std::uint8_t> report, ParsedReport& out) noexcept override;

 private:
  ParseError parse_imu_report(std::span<const std::uint8_t> report, std::size_t common,
                              ParsedReport& out) noexcept;
};

}  // namespace proprio::drivers::sony
