// Valve device calibration: the 0x01 range feature report and the device config, read with
// feature 0x10 then repeated 0x11 chunks {0x11, len <= 62, payload} until len 0; the payload
// concatenation is a zlib stream of JSON (docs/devices.md; checked byte-for-byte against the
// real chunk captures in shared/data/hid/valve-*/).
// JSON fields used: acc_bias, acc_scale, gyro_bias, gyro_scale (Vive: top level; Index: inside
// "imu"), and the IMU pose: Index imu.plus_x / imu.plus_z / imu.position, Vive trackref_from_imu.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "proprio/drivers/parser.hpp"
#include "proprio/drivers/parser_factory.hpp"
#include "proprio/drivers/valve/valve_imu.hpp"

namespace proprio::drivers::valve {

inline constexpr std::uint8_t kRangeReportId = 0x01;
inline constexpr std::uint8_t kConfigStartReportId = 0x10;
inline constexpr std::uint8_t kConfigChunkReportId = 0x11;
inline constexpr std::size_t kConfigChunkMaxPayload = 62;

// Applies feature report 0x01 {id, gyro code, accel code, ...}. Codes above 3 are bad_value
// (the MPU-6500 has four ranges).
ParseError apply_range_report(std::span<const std::uint8_t> report, ImuCalibration& cal) noexcept;

// Where the IMU sits on the device, as the config states it.
struct ImuPose {
  bool valid = false;
  glm::mat3 R_device_imu{1.0f};   // columns: IMU x, y, z axes in the device frame
  glm::vec3 p_device_imu_m{0.0f};
  // Vive configs give trackref_from_imu as 7 numbers (4 rotation + 3 position) instead; kept
  // raw because the rotation's component order is not documented in our sources.
  bool has_trackref_from_imu = false;
  std::array<float, 7> trackref_from_imu{};
};

// Reads bias/scale into `cal` and the pose into `pose`; false with a one-line `error` for JSON
// that does not parse or fields of the wrong shape. Missing fields keep their defaults.
bool apply_config_json(std::string_view json, ImuCalibration& cal, ImuPose& pose, std::string& error);

// A ParserConfig as every Valve parser reads it, onto `cal` (which holds the variant's defaults):
// feature_reports: the 0x01 range reply and/or the 0x11 config chunk replies in read order (a
// 0x10 reply is accepted and ignored), inflated and applied as the config; then config_json
// (an already-inflated config, e.g. `proprio decode --config x.json`). False with a one-line
// `error` naming the report at fault; `cal` and `pose` are then partly written, so callers pass
// copies they can drop.
bool apply_parser_config(const ParserConfig& config, ImuCalibration& cal, ImuPose& pose, std::string& error);

// Collects 0x11 chunk replies in order and inflates them.
class ConfigReader {
 public:
  // wrong_report_id unless 0x11; too_short when the length byte claims more than the report has;
  // bad_value for a length above 62 or a chunk after the end marker.
  ParseError add_chunk(std::span<const std::uint8_t> report);
  [[nodiscard]] bool complete() const noexcept { return complete_; }
  [[nodiscard]] bool empty() const noexcept { return payload_.empty(); }
  // zlib-inflates the payload; false with a one-line error for a truncated or corrupt stream.
  bool inflate(std::string& json, std::string& error) const;

 private:
  std::vector<std::uint8_t> payload_;
  bool complete_ = false;
};

}  // namespace proprio::drivers::valve
