// Encodes synthesised samples as a Valve Index HMD / wired Index controller IMU stream:
// report 0x20, 52 B = id + 3 ring slots {int16 acc[3], int16 gyro[3], u32 ticks @ 48 MHz,
// u8 seq} little-endian (../shared/docs/devices.md). As in the real captures, the ring
// write slot advances by one per sample independently of seq (so across the seq wrap
// 255 -> 0 the slots still rotate), each report carries the 3 newest samples, and the
// first report after opening holds stale samples from long before.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "proprio/drivers/fake/imu_synth.hpp"

namespace proprio::drivers::fake {

inline constexpr std::size_t kIndexImuReportSize = 52;
inline constexpr std::int64_t kIndexTickHz = 48'000'000;

struct IndexStreamConfig {
  std::uint32_t ticks_per_sample = 48'000;  // HMD 1 kHz; wired controller 192 773
  std::uint32_t first_ticks = 0;             // device counter at the first sample
  std::uint8_t first_seq = 0;
  std::uint8_t first_slot = 0;
  // New samples between reports, cycled: the HMD captures show reports every 2-3 samples,
  // the wired controller one report per sample.
  std::array<std::uint8_t, 4> samples_per_report{2, 3, 2, 3};
  std::uint8_t pattern_length = 4;
};

class IndexImuEncoder {
 public:
  explicit IndexImuEncoder(const IndexStreamConfig& config) noexcept;

  // Device tick counter (32 bit, wraps every ~89.5 s) of the next sample.
  [[nodiscard]] std::uint32_t next_ticks() const noexcept { return ticks_; }
  [[nodiscard]] std::uint8_t next_seq() const noexcept { return seq_; }

  // Stores one sample (its register counts) in the ring. Returns true when a report is due,
  // and then writes it to `report`.
  bool push(const SynthSample& s, std::span<std::uint8_t, kIndexImuReportSize> report) noexcept;
  // A report as the device sends first after opening: three old samples, seconds stale.
  void stale_report(std::span<std::uint8_t, kIndexImuReportSize> report) const noexcept;

 private:
  struct Slot {
    std::array<std::int16_t, 3> acc{};
    std::array<std::int16_t, 3> gyr{};
    std::uint32_t ticks = 0;
    std::uint8_t seq = 0;
  };
  void write(std::span<std::uint8_t, kIndexImuReportSize> report, const std::array<Slot, 3>& ring) const noexcept;

  IndexStreamConfig config_;
  std::array<Slot, 3> ring_{};
  std::uint32_t ticks_;
  std::uint8_t seq_;
  std::uint8_t slot_;
  std::uint8_t pending_ = 0;
  std::uint8_t pattern_pos_ = 0;
  std::uint8_t filled_ = 0;  // samples in the ring since the stream started (up to 3)
};

// Feature report 0x01 (64 B) {0x01, gyro code, accel code}: gyro = 250 << code deg/s,
// accel = 2 << code g (MPU-6500 codes, devices.md). The codes are chosen from the model.
[[nodiscard]] std::vector<std::uint8_t> index_range_report(const ImuModel& model);
// The device config as JSON (the inflated form of the 0x10/0x11 chunks): imu.acc_bias,
// acc_scale, gyro_bias, gyro_scale, plus_x, plus_z, position, like a real Index's config.
// The factory calibration is perfect here: the biases equal the model's.
[[nodiscard]] std::string index_config_json(const ImuModel& model, std::string_view device_class,
                                            std::string_view serial);
// The config as the device serves it: one 0x10 reply, then 0x11 chunks {id, len <= 62,
// zlib payload} ending with a zero-length chunk. Each reply is 64 bytes.
[[nodiscard]] std::vector<std::vector<std::uint8_t>> index_config_chunks(const std::string& json);

}  // namespace proprio::drivers::fake
