// DualSense / DualSense Edge (054c:0ce6 / 0df2) input reports, USB and Bluetooth.
// Layout (Linux hid-playstation.c struct dualsense_input_report; docs/devices.md):
//   USB: id 0x01, 64 B, common block at 1.
//   BT:  id 0x31, 78 B, common block at 2, CRC32 (seed 0xA1 + bytes 0..73) LE at 74..77.
//        id 0x01, 10 B: the simple report sent until feature 0x05 is read; ignored (no IMU).
//   Common block (offset from its start): 0 lx, 1 ly, 2 rx, 3 ry, 4 L2, 5 R2 (u8), 6 seq u8,
//   7..10 buttons, 15..20 gyro int16 x,y,z, 21..26 accel int16 x,y,z, 27..30 sensor
//   timestamp u32 (1/3 us), 52 status (battery low nibble x10 %, charging high nibble).
// Calibration: feature 0x05, same field order and kernel math as the DS4 over USB.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "proprio/drivers/sony/ds_parser_base.hpp"

namespace proprio::drivers::sony {

namespace dualsense {
inline constexpr std::uint8_t kUsbReportId = 0x01;
inline constexpr std::size_t kUsbReportSize = 64;
inline constexpr std::size_t kUsbCommonOffset = 1;
inline constexpr std::uint8_t kBtReportId = 0x31;
inline constexpr std::size_t kBtReportSize = 78;
inline constexpr std::size_t kBtCommonOffset = 2;
inline constexpr std::uint8_t kBtSimpleReportId = 0x01;
inline constexpr std::size_t kBtSimpleReportSize = 10;

inline constexpr std::size_t kSticks = 0;     // lx, ly, rx, ry
inline constexpr std::size_t kTriggers = 4;   // L2, R2
inline constexpr std::size_t kSeq = 6;
inline constexpr std::size_t kButtons = 7;    // 4 bytes
inline constexpr std::size_t kGyro = 15;
inline constexpr std::size_t kAccel = 21;
inline constexpr std::size_t kTimestamp = 27; // u32
inline constexpr std::size_t kStatus = 52;
inline constexpr std::size_t kCommonSize = 63;

inline constexpr TickPeriod kTickPeriod{1'000, 3};  // 1/3 us per tick, wraps ~1431.7 s
inline constexpr unsigned kTimestampBits = 32;
inline constexpr unsigned kSeqBits = 8;
}  // namespace dualsense

// InputState: as Ds4Parser's (buttons[0..2] packed into bits 0..23 with buttons[2] bit 2 =
// mic mute; axes 0/1 left stick, 2 R2, 3 L2, 4/5 right stick); battery from the status byte.
class DualSenseParser final : public DsParserBase {
 public:
  explicit DualSenseParser(SonyBus bus) noexcept;
  DualSenseParser(SonyBus bus, const DsImuCalibration& calibration) noexcept;

  ParseError parse(std::span<const std::uint8_t> report, ParsedReport& out) noexcept override;

 private:
  ParseError parse_imu_report(std::span<const std::uint8_t> report, std::size_t common,
                              ParsedReport& out) noexcept;
};

}  // namespace proprio::drivers::sony
