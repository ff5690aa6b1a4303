#include <zlib.h>

#include <cstdio>

#include <nlohmann/json.hpp>

#include "proprio/drivers/valve/valve_config.hpp"

namespace proprio::drivers::valve {

using nlohmann::json;

ParseError apply_range_report(std::span<const std::uint8_t> report, ImuCalibration& cal) noexcept {
  if (report.empty() || report[0] != kRangeReportId) return ParseError::wrong_report_id;
  if (report.size() < 3) return ParseError::too_short;
  const std::uint8_t gyro_code = report[1];
  const std::uint8_t accel_code = report[2];
  if (gyro_code > 3 || accel_code > 3) return ParseError::bad_value;
  cal.gyro_range_radps = gyro_range_radps_for_code(gyro_code);
  cal.acc_range_mps2 = accel_range_mps2_for_code(accel_code);
  return ParseError::none;
}

namespace {

// Reads a numeric array of exactly N entries; absent keeps `out`, wrong shape is an error.
template <std::size_t N>
bool read_floats(const json& obj, const char* key, float (&out)[N], bool& found, std::string& error) {
  found = false;
  const auto it = obj.find(key);
  if (it == obj.end()) return true;
  if (!it->is_array() || it->size() != N) {
    error = std::string("config field '") + key + "' must be an array of " + std::to_string(N) + " numbers";
    return false;
  }
  for (std::size_t i = 0; i < N; ++i) {
    if (!(*it)[i].is_number()) {
      error = std::string("config field '") + key + "' holds a non-number";
      return false;
    }
    out[i] = (*it)[i].get<float>();
  }
  found = true;
  return true;
}

bool read_vec3(const json& obj, const char* key, glm::vec3& v, std::string& error) {
  float f[3];
  bool found = false;
  if (!read_floats(obj, key, f, found, error)) return false;
  if (found) v = glm::vec3(f[0], f[1], f[2]);
  return true;
}

}  // namespace

bool apply_config_json(std::string_view text, ImuCalibration& cal, ImuPose& pose, std::string& error) {
  const json doc = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded() || !doc.is_object()) {
    error = "device config is not a JSON object";
    return false;
  }
  // Index configs nest the IMU block under "imu"; Vive configs keep it at the top level.
  const auto imu_it = doc.find("imu");
  const json& imu = (imu_it != doc.end() && imu_it->is_object()) ? *imu_it : doc;
  if (!read_vec3(imu, "acc_bias", cal.acc_bias_mps2, error) ||
      !read_vec3(imu, "acc_scale", cal.acc_scale, error) ||
      !read_vec3(imu, "gyro_bias", cal.gyro_bias_radps, error) ||
      !read_vec3(imu, "gyro_scale", cal.gyro_scale, error)) {
    return false;
  }

  glm::vec3 plus_x(0.0f), plus_z(0.0f), position(0.0f);
  const bool has_x = imu.contains("plus_x"), has_z = imu.contains("plus_z");
  if (!read_vec3(imu, "plus_x", plus_x, error) || !read_vec3(imu, "plus_z", plus_z, error) ||
      !read_vec3(imu, "position", position, error)) {
    return false;
  }
  if (has_x && has_z) {
    // y completes the right-handed frame; the config's axes are unit length and orthogonal
    // to ~1e-8, which is not re-checked here.
    pose.R_device_imu = glm::mat3(plus_x, glm::cross(plus_z, plus_x), plus_z);
    pose.p_device_imu_m = position;
    pose.valid = true;
  }
  float trackref[7];
  bool has_trackref = false;
  if (!read_floats(doc, "trackref_from_imu", trackref, has_trackref, error)) return false;
  if (has_trackref) {
    for (std::size_t i = 0; i < 7; ++i) pose.trackref_from_imu[i] = trackref[i];
    pose.has_trackref_from_imu = true;
  }
  return true;
}

namespace {
std::string feature_error(std::size_t index, std::uint8_t id, const char* what) {
  char prefix[64];
  std::snprintf(prefix, sizeof prefix, "feature report %zu (id 0x%02x): ", index + 1, id);
  return prefix + std::string(what);
}
}  // namespace

bool apply_parser_config(const ParserConfig& config, ImuCalibration& cal, ImuPose& pose, std::string& error) {
  ConfigReader reader;
  for (std::size_t i = 0; i < config.feature_reports.size(); ++i) {
    const auto& report = config.feature_reports[i];
    const std::uint8_t id = report.empty() ? 0 : report[0];
    ParseError e = ParseError::none;
    if (report.empty()) {
      e = ParseError::too_short;
    } else if (id == kRangeReportId) {
      e = apply_range_report(report, cal);
    } else if (id == kConfigChunkReportId) {
      const bool done = reader.complete();
      e = reader.add_chunk(report);
      if (e == ParseError::bad_value) {
        // Say which rule the chunk broke: a config read late is only ever seen in a log line.
        error = feature_error(i, id, done ? "config chunk after the end chunk (length 0)" : "config chunk length byte ");
        if (!done) error += std::to_string(report[1]) + " is above " + std::to_string(kConfigChunkMaxPayload);
        return false;
      }
    } else if (id != kConfigStartReportId) {
      error = feature_error(i, id, "not a Valve calibration report (expected 0x01 range or 0x11 config chunks)");
      return false;
    }
    if (e != ParseError::none) {
      error = feature_error(i, id, to_string(e));
      return false;
    }
  }
  if (!reader.empty()) {
    std::string text;
    if (!reader.inflate(text, error) || !apply_config_json(text, cal, pose, error)) return false;
  }
  return config.config_json.empty() || apply_config_json(config.config_json, cal, pose, error);
}

ParseError ConfigReader::add_chunk(std::span<const std::uint8_t> report) {
  if (report.empty() || report[0] != kConfigChunkReportId) return ParseError::wrong_report_id;
  if (report.size() < 2) return ParseError::too_short;
  const std::size_t length = report[1];
  if (length > kConfigChunkMaxPayload || complete_) return ParseError::bad_value;
  if (report.size() < 2 + length) return ParseError::too_short;
  if (length == 0) {
    complete_ = true;
    return ParseError::none;
  }
  payload_.insert(payload_.end(), report.begin() + 2, report.begin() + 2 + static_cast<std::ptrdiff_t>(length));
  return ParseError::none;
}

bool ConfigReader::inflate(std::string& json_text, std::string& error) const {
  json_text.clear();
  if (payload_.empty()) {
    error = "no config chunks (feature 0x11) were read";
    return false;
  }
  z_stream zs{};
  if (inflateInit(&zs) != Z_OK) {
    error = "zlib could not start";
    return false;
  }
  // zlib's API takes a non-const pointer but does not write through next_in.
  zs.next_in = const_cast<Bytef*>(payload_.data());
  zs.avail_in = static_cast<uInt>(payload_.size());
  unsigned char buffer[4096];
  int rc = Z_OK;
  while (rc == Z_OK) {
    zs.next_out = buffer;
    zs.avail_out = sizeof buffer;
    rc = ::inflate(&zs, Z_NO_FLUSH);
    if (rc == Z_OK || rc == Z_STREAM_END) {
      json_text.append(reinterpret_cast<const char*>(buffer), sizeof buffer - zs.avail_out);
    }
    if (rc == Z_BUF_ERROR && zs.avail_in == 0) break;  // input ended before the stream did
    if (json_text.size() > (std::size_t{16} << 20)) {
      rc = Z_DATA_ERROR;  // a config is ~20 KB; refuse a zip bomb
      break;
    }
  }
  inflateEnd(&zs);
  if (rc != Z_STREAM_END) {
    error = rc == Z_BUF_ERROR || rc == Z_OK ? "config zlib stream is truncated (missing 0x11 chunks?)"
                                            : "config zlib stream is corrupt";
    json_text.clear();
    return false;
  }
  return true;
}

}  // namespace proprio::drivers::valve
