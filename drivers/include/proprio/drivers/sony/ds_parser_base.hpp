// What the DualShock 4 and DualSense parsers share: the kernel calibration (feature 0x02 /
// 0x05, hid-playstation.c math), the statistics, and the one-sample-per-report stream
// (a sequence counter for lost reports, a sensor timestamp unwrapped to 64 bits, repeats
// of the same IMU sample counted as duplicates). Each subclass only knows its byte layout.
#pragma once

#include <cstdint>

#include "proprio/drivers/parser.hpp"
#include "proprio/drivers/sony/ds_calibration.hpp"
#include "proprio/drivers/sony/sony_bus.hpp"
#include "proprio/drivers/unwrap.hpp"

namespace proprio::drivers::sony {

class DsParserBase : public ImuParser {
 public:
  void reset() noexcept override;
  [[nodiscard]] const ParseStats& stats() const noexcept override { return stats_; }

  void set_calibration(const DsImuCalibration& calibration) noexcept;
  [[nodiscard]] const DsImuCalibration& calibration() const noexcept { return calibration_; }
  // False while the kernel's fallback scale is in use (no calibration report seen yet).
  [[nodiscard]] bool has_device_calibration() const noexcept { return has_device_calibration_; }

 protected:
  struct StreamLayout {
    unsigned timestamp_bits;
    TickPeriod tick_period;
    unsigned seq_bits;
  };
  // `calibration` null: the kernel's fallback scale until a calibration report arrives.
  DsParserBase(SonyBus bus, const DsImuCalibration* calibration, StreamLayout layout) noexcept;

  ParseError reject(ParseError e) noexcept;
  // A calibration feature report seen in the stream (or replayed at start-up).
  ParseError accept_calibration(std::span<const std::uint8_t> report, CalibrationReportKind kind) noexcept;
  // The sequence counter, sensor timestamp and int16 gyro/accel triples of one full input
  // report: emits at most one sample (none when the IMU had nothing new).
  ParseError emit_sample(std::uint64_t raw_seq, std::uint64_t raw_ticks, const std::uint8_t* gyro,
                         const std::uint8_t* accel, ParsedReport& out) noexcept;

  [[nodiscard]] SonyBus bus() const noexcept { return bus_; }
  ParseStats stats_{};

 private:
  SonyBus bus_;
  StreamLayout layout_;
  DsImuCalibration calibration_;
  DsSiScale scale_;
  bool has_device_calibration_ = false;
  TickUnwrapper clock_;
  std::int64_t newest_ticks_ = 0;
  SequenceTracker seq_;
};

}  // namespace proprio::drivers::sony
