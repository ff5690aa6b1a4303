// Encoder for PS Move ZCM1 input reports: the inverse of PsMoveParser (ImuSample -> the 49
// report bytes), so the fake hands speak exactly the wire format a real Move sends and go
// through the real parser. Layout: psmove_layout.hpp.
//
// ozz-style job: fill the inputs, call Validate(), then Run(). No allocation, no exceptions.
// Quantisation: each value is rounded to the nearest count and clamped to the sensor's
// range (u16 for accel/gyro after the 0x8000 offset, 12-bit signed for the magnetometer), so
// a round trip through PsMoveParser returns every in-range value within half a count.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "proprio/drivers/imu_sample.hpp"
#include "proprio/drivers/sony/psmove_calibration.hpp"

namespace proprio::drivers::sony {

struct PsMoveZcm1EncodeJob {
  // Inputs.
  std::array<ImuSample, 2> samples{};  // [0] 1st half-frame (older), [1] 2nd (newer);
                                       // SI, sensor frame. Only samples[1].t_ns is sent
                                       // (the report timestamp); samples[1].mag_uT is the
                                       // report's magnetometer reading.
  PsMoveImuCalibration calibration = psmove_nominal_calibration(PsMoveModel::zcm1);
  std::uint8_t seq = 0;                // low 4 bits used
  std::uint32_t buttons = 0;           // PsMoveParser's packing (byte1 << 24 | ... | byte4 & 0xF0)
  std::array<float, 2> trigger{};      // 0..1 per half-frame
  std::uint8_t battery = 5;            // 0..5, 0xEE charging, 0xEF charged
  std::uint16_t temperature = 0x800;   // raw 12-bit ADC value

  // Output: at least 49 bytes; exactly 49 are written.
  std::span<std::uint8_t> output{};

  // True when the output is large enough, every scale is finite and non-zero and every
  // input value is finite.
  [[nodiscard]] bool Validate() const noexcept;
  // Writes the report; false (output untouched) when Validate() fails.
  bool Run() const noexcept;
};

// The three feature 0x10 replies (tags 0x00, 0x01, 0x82) a ZCM1 would send for
// `calibration`, so a fake Move can answer the real start-up sequence. Inverse of
// PsMoveCalibrationAssembler: the +-1 g readings sit at bias +- 1 g in counts, the 80 rpm
// gyro readings at 80 rpm in counts, gyro bias 0 and gyro_fact 1.0. The ZCM1 blob has no
// gyro bias the decoder uses, so calibration.gyro_bias must be 0 (it is estimated at run time).
struct PsMoveZcm1CalibrationEncodeJob {
  // Input.
  PsMoveImuCalibration calibration = psmove_nominal_calibration(PsMoveModel::zcm1);
  // Output: three blocks of at least 49 bytes each.
  std::array<std::span<std::uint8_t>, 3> blocks{};

  // True when every block is large enough, the scales are finite and positive, the
  // readings fit the 16-bit fields and the gyro bias is 0.
  [[nodiscard]] bool Validate() const noexcept;
  bool Run() const noexcept;
};

}  // namespace proprio::drivers::sony
