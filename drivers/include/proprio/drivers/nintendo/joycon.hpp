// Nintendo Joy-Con (L 057e:2006, R 057e:2007) IMU in standard full mode, input report 0x30.
//
// Layout (dekuNukem Nintendo_Switch_Reverse_Engineering bluetooth_hid_notes.md /
// imu_sensor_notes.md; checked against the real left Joy-Con UART capture in
// shared/data/hid/nintendo-joycon/): 49 bytes; byte 1 = 8-bit timer, 2 = battery/connection,
// 3..5 buttons, 6..11 sticks, 12 vibrator, 13..48 = 3 frames x {int16 acc x,y,z, gyro x,y,z},
// oldest first, 5 ms apart (one report every 15 ms).
//
// Time: the timer advances by 3 per report (one count per 5 ms frame, measured in the capture:
// 293 of 315 steps are 3, the rest 2/4 jitter or 6 = one lost report). The parser therefore
// counts frames: each report carries 3 new frames, a timer step of about 3k means k-1 lost
// reports, and frame n has t_ns = n * 5 ms on the Joy-Con's clock.
//
// Calibration: SPI 0x6020, 24 bytes = int16 acc_origin[3], acc_coeff[3], gyro_origin[3],
// gyro_coeff[3] (spi_flash_notes.md), applied as in imu_sensor_notes.md / hid-nintendo:
//   acc_g     = raw * 4 / (acc_coeff - acc_origin)          (origin not subtracted from raw)
//   gyro_dps  = (raw - gyro_origin) * 936 / (gyro_coeff - gyro_origin)   (70 mdps/digit)
// Mirrored axis: the right Joy-Con's IMU is mounted so that its y and z axes are negated relative
// to the left one (hid-nintendo negates them "to be consistent with the left joy-con"). The parser
// does the same, so both Joy-Cons report in one frame: x toward the triggers, y left, z up out of
// the face (hid-nintendo's description).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include <glm/vec3.hpp>

#include "proprio/drivers/parser.hpp"
#include "proprio/drivers/unwrap.hpp"

namespace proprio::drivers::nintendo {

inline constexpr std::uint8_t kFullReportId = 0x30;
inline constexpr std::uint8_t kSubcommandReplyId = 0x21;
inline constexpr std::size_t kFullReportSize = 49;
inline constexpr std::size_t kMaxReportSize = 64;  // largest Joy-Con input report (0x31 NFC/IR)
inline constexpr std::size_t kImuOffset = 13;
inline constexpr std::size_t kFrameSize = 12;
inline constexpr std::size_t kFramesPerReport = 3;
inline constexpr std::int64_t kFramePeriodNs = 5'000'000;
inline constexpr std::uint32_t kFactoryImuCalAddress = 0x6020;
inline constexpr std::size_t kImuCalSize = 24;

enum class Side : std::uint8_t { left, right };

// The 24 bytes at SPI 0x6020, as int16 fields.
struct ImuFactoryCal {
  std::array<std::int16_t, 3> acc_origin{0, 0, 0};
  std::array<std::int16_t, 3> acc_coeff{16384, 16384, 16384};
  std::array<std::int16_t, 3> gyro_origin{0, 0, 0};
  std::array<std::int16_t, 3> gyro_coeff{13371, 13371, 13371};
};

// Decodes the raw 24 calibration bytes. bad_value when a coefficient equals its origin (the
// conversion would divide by zero), too_short for fewer than 24 bytes.
ParseError decode_imu_cal(std::span<const std::uint8_t> spi_bytes, ImuFactoryCal& cal) noexcept;

// Extracts and decodes the calibration from a subcommand 0x10 (SPI read) reply, report 0x21:
// ACK @13, subcommand 0x10 @14, address u32 LE @15, length @19, data from 20. wrong_report_id
// unless 0x21; bad_value when it is not a reply to a 24-byte read of 0x6020.
ParseError decode_imu_cal_reply(std::span<const std::uint8_t> report, ImuFactoryCal& cal) noexcept;

class JoyconParser final : public ImuParser {
 public:
  JoyconParser(Side side, const ImuFactoryCal& cal) noexcept;

  // Accepts 0x30 reports of 49..64 bytes (some hosts pad input reports to 64).
  // Input state: buttons = bytes 3 | 4 << 8 | 5 << 16; axes[0..1] = this side's stick,
  // uncalibrated (raw - 2048) / 2048 with +y up; battery = level (byte 2 bits 5..7) / 4.
  ParseError parse(std::span<const std::uint8_t> report, ParsedReport& out) noexcept override;
  void reset() noexcept override;
  [[nodiscard]] const ParseStats& stats() const noexcept override { return stats_; }
  [[nodiscard]] Side side() const noexcept { return side_; }

 private:
  Side side_;
  glm::vec3 acc_k_{0.0f};      // m/s^2 per LSB
  glm::vec3 gyr_k_{0.0f};      // rad/s per LSB
  glm::vec3 gyr_origin_{0.0f};
  glm::vec3 mirror_{1.0f};     // (1, -1, -1) for the right Joy-Con
  CounterUnwrapper timer_{8};
  std::int64_t last_timer_ = 0;
  std::uint64_t frame_ = 0;    // index of the next frame to emit
  bool started_ = false;
  ParseStats stats_{};
};

}  // namespace proprio::drivers::nintendo
