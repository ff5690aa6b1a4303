// PlayStation VR (054c:09af) sensor reports from USB interface 4: 64 bytes, no report id.
// Layout (Monado psvr_packet.c, from OpenHMD; docs/devices.md): 0 buttons, 2 volume u16,
// 5 state, two samples at 16 and 32, each {u32 tick (1 MHz, 24 bits used), gyro int16 x3,
// accel int16 x3}, 53 raw buttons u16, 55 proximity u16 (~150 off-head .. 1023 worn), 63 seq.
// Each int16 triple is stored in the order y, x, z (Monado's reading); we output x, y, z.
// Scale (Monado): accel / 16384 -> g; gyro * 0.00105 -> rad/s (Monado calls the unit
// "unknown"; it matches a +-2000 deg/s gyro at 16.4 counts per deg/s).
// No real sensor report was ever published; tests build reports from these offsets.
// A report whose two sample ticks are more than 5 ms apart is rejected as bad_value.
//
// InputState: buttons = byte 0; axes[0] = proximity 0..1 (raw / 1023); axes[1] = volume
// as sent (raw u16 / 65535). Battery: none (-1).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "proprio/drivers/parser.hpp"
#include "proprio/drivers/unwrap.hpp"

namespace proprio::drivers::sony {

namespace psvr {
inline constexpr std::size_t kSensorReportSize = 64;
inline constexpr std::size_t kButtons = 0;
inline constexpr std::size_t kVolume = 2;
inline constexpr std::size_t kSample0 = 16;
inline constexpr std::size_t kSample1 = 32;
inline constexpr std::size_t kSampleTick = 0;   // within a sample
inline constexpr std::size_t kSampleGyro = 4;
inline constexpr std::size_t kSampleAccel = 10;
inline constexpr std::size_t kProximity = 55;
inline constexpr std::size_t kSeq = 63;

inline constexpr unsigned kTickBits = 24;
inline constexpr TickPeriod kTickPeriod = TickPeriod::from_hz(1'000'000);
inline constexpr unsigned kSeqBits = 8;
// Largest tick step between the two samples of one report we accept (nominal ~500).
inline constexpr std::uint32_t kMaxSampleSpacingTicks = 5'000;
inline constexpr float kAccelCountsPerG = 16384.0f;
inline constexpr float kGyroRadpsPerCount = 0.00105f;
}  // namespace psvr

class PsvrParser final : public ImuParser {
 public:
  PsvrParser() noexcept = default;

  ParseError parse(std::span<const std::uint8_t> report, ParsedReport& out) noexcept override;
  void reset() noexcept override;
  [[nodiscard]] const ParseStats& stats() const noexcept override { return stats_; }

 private:
  TickUnwrapper clock_{psvr::kTickBits, psvr::kTickPeriod};
  std::int64_t newest_ticks_ = 0;
  SequenceTracker seq_{psvr::kSeqBits};
  ParseStats stats_{};
};

}  // namespace proprio::drivers::sony
