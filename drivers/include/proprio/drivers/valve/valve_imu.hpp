// Valve Lighthouse IMU report 0x20 (HTC Vive HMD, Valve Index HMD, Index controller on cable).
//
// Layout (docs/devices.md, Monado vive driver, checked against the libsurvive usbmon captures in
// shared/data/hid/valve-*/): 52 bytes = id 0x20 + 3 slots x {int16 acc[3], int16 gyro[3],
// uint32 ticks @ 48 MHz, uint8 seq}, little-endian. The slots are a ring (slot = seq mod 3), so a
// report holds the 3 newest samples in slot order, and consecutive reports repeat samples.
//
// Output: unique samples oldest first, SI in the IMU chip's frame (no axis flips here; the
// IMU-to-device pose is in the config, see valve_config.hpp):
//   acc_mps2  = raw * acc_range / 32768 * acc_scale - acc_bias
//   gyr_radps = raw * gyro_range / 32768 * gyro_scale - gyro_bias
// t_ns is the 48 MHz tick counter unwrapped from 32 to 64 bits.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include <glm/vec3.hpp>

#include "proprio/drivers/parser.hpp"
#include "proprio/drivers/unwrap.hpp"

namespace proprio::drivers::valve {

inline constexpr std::uint8_t kImuReportId = 0x20;
inline constexpr std::size_t kImuReportSize = 52;
inline constexpr std::size_t kImuSlots = 3;
inline constexpr std::size_t kImuSlotSize = 17;
inline constexpr std::int64_t kTickHz = 48'000'000;
inline constexpr std::int64_t kRestartTicks = kTickHz;  // 1 s

enum class Variant : std::uint8_t { vive_hmd, index_hmd, index_controller };

// Full-scale ranges and the config's per-axis bias/scale, ready to apply per sample.
struct ImuCalibration {
  float acc_range_mps2 = 0.0f;    // +- full scale
  float gyro_range_radps = 0.0f;  // +- full scale
  glm::vec3 acc_scale{1.0f};
  glm::vec3 acc_bias_mps2{0.0f};
  glm::vec3 gyro_scale{1.0f};
  glm::vec3 gyro_bias_radps{0.0f};
};

// The formula above with its per-axis factors (range / 32768 x scale) worked out once: the
// wired 0x20 reports and the Watchman radio's IMU events share it.
class ImuScaler {
 public:
  explicit ImuScaler(const ImuCalibration& cal) noexcept
      : acc_k_(cal.acc_scale * (cal.acc_range_mps2 / 32768.0f)),
        gyr_k_(cal.gyro_scale * (cal.gyro_range_radps / 32768.0f)),
        acc_bias_mps2_(cal.acc_bias_mps2),
        gyro_bias_radps_(cal.gyro_bias_radps) {}
  // Raw counts (device axes, no flips) into `s`: acceleration, angular rate, no magnetometer.
  void apply(const glm::vec3& acc_raw, const glm::vec3& gyr_raw, ImuSample& s) const noexcept {
    s.acc_mps2 = acc_raw * acc_k_ - acc_bias_mps2_;
    s.gyr_radps = gyr_raw * gyr_k_ - gyro_bias_radps_;
    s.mag_uT = glm::vec3(0.0f);
    s.has_mag = false;
  }

 private:
  glm::vec3 acc_k_, gyr_k_, acc_bias_mps2_, gyro_bias_radps_;
};

// Facts per variant; the default ranges are used until a 0x01 range report is applied.
struct VariantInfo {
  Variant variant;
  std::string_view name;     // parser name (proprio decode --device)
  std::string_view product;
  std::uint16_t vid;
  std::uint16_t pid;
  std::uint8_t default_gyro_code;   // MPU-6500 code: 250 << code deg/s
  std::uint8_t default_accel_code;  // 2 << code g
  std::int64_t nominal_period_ticks;  // measured in the captures (48 MHz ticks)
  // Monado's sensor-to-device axis flips, kept as data for fusion (not applied here):
  // each output axis = sign * input axis[index]. axis_known is false where our sources give
  // none (the Index controller: use the config's imu.plus_x / plus_z pose instead).
  bool axis_known;
  std::int8_t axis_index[3];
  std::int8_t axis_sign[3];
};

// Defaults: HMDs read ~8192 LSB/g at rest (+-4 g) and use Monado's +-500 deg/s default; the
// wired Index controller reads ~4096 LSB/g (+-8 g) and takes the watchman's reply 01 03 02
// (+-2000 deg/s). Periods: HMD 48 000 ticks (1 kHz), controller 192 773 ticks (4.016 ms).
[[nodiscard]] const VariantInfo* find_variant(std::string_view name) noexcept;
[[nodiscard]] const VariantInfo& variant_info(Variant v) noexcept;

// Ranges for MPU-6500 range codes (feature report 0x01 {id, gyro code, accel code}).
[[nodiscard]] float gyro_range_radps_for_code(std::uint8_t code) noexcept;
[[nodiscard]] float accel_range_mps2_for_code(std::uint8_t code) noexcept;
[[nodiscard]] ImuCalibration default_calibration(Variant v) noexcept;

// Stateful parser for one IMU stream. The first report after construction/reset() is dropped
// and its samples counted as stale: the device's ring still holds samples from before the
// stream started (seen in the Index HMD and wired controller captures, 18 s / 10 s off).
// A report whose every sample is more than kRestartTicks older than the newest one means the
// device clock restarted under an open stream: the parser starts a new epoch there, with time
// continuing one nominal period after the last sample, so t_ns never goes backwards.
class ImuReportParser final : public ImuParser {
 public:
  ImuReportParser(Variant variant, const ImuCalibration& calibration) noexcept;

  ParseError parse(std::span<const std::uint8_t> report, ParsedReport& out) noexcept override;
  void reset() noexcept override;
  [[nodiscard]] const ParseStats& stats() const noexcept override { return stats_; }
  [[nodiscard]] const ImuCalibration& calibration() const noexcept { return calibration_; }
  [[nodiscard]] Variant variant() const noexcept { return variant_; }

 private:
  Variant variant_;
  ImuCalibration calibration_;
  ImuScaler scaler_;
  TickUnwrapper ticks_{32, TickPeriod::from_hz(kTickHz)};
  std::int64_t epoch_offset_ns_ = 0;  // added to the tick time after a device clock restart
  std::int64_t last_t_ns_ = 0;
  bool first_report_seen_ = false;
  bool stream_started_ = false;
  std::int64_t newest_ticks_ = 0;
  std::uint8_t last_seq_ = 0;
  std::uint64_t seq64_ = 0;
  ParseStats stats_{};
};

}  // namespace proprio::drivers::valve
