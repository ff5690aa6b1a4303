// Family factory for the Valve Lighthouse IMU parsers. ParserConfig use:
// - feature_reports: the 0x01 range reply, and/or the 0x11 config chunk replies in read order
//   (a 0x10 reply is accepted and ignored), which are inflated and applied as the config;
// - config_json: an already-inflated config (e.g. `proprio decode --config x.json`), applied last.
// The same inputs build the wired parsers (valve_imu.hpp) and the Watchman receivers' (watchman.hpp).
#include <cstdio>

#include "../families.hpp"
#include "proprio/drivers/valve/valve_config.hpp"
#include "proprio/drivers/valve/valve_imu.hpp"
#include "proprio/drivers/valve/valve_protocol.hpp"
#include "proprio/drivers/valve/watchman.hpp"

namespace proprio::drivers::detail {

namespace {
std::string feature_error(std::size_t index, std::uint8_t id, const char* what) {
  char prefix[64];
  std::snprintf(prefix, sizeof prefix, "feature report %zu (id 0x%02x): ", index + 1, id);
  return prefix + std::string(what);
}
}  // namespace

std::unique_ptr<ImuParser> make_valve_parser(std::string_view name, const ParserConfig& config,
                                             std::string& error) {
  const valve::VariantInfo* info = valve::find_variant(name);
  const valve::WatchmanVariant* watchman = valve::find_watchman_variant(name);
  if (info == nullptr && watchman == nullptr) return nullptr;

  valve::ImuCalibration cal =
      info != nullptr ? valve::default_calibration(info->variant) : valve::default_watchman_calibration();
  valve::ImuPose pose;
  valve::ConfigReader reader;
  for (std::size_t i = 0; i < config.feature_reports.size(); ++i) {
    const auto& report = config.feature_reports[i];
    const std::uint8_t id = report.empty() ? 0 : report[0];
    ParseError e = ParseError::none;
    if (report.empty()) {
      e = ParseError::too_short;
    } else if (id == valve::kRangeReportId) {
      e = valve::apply_range_report(report, cal);
    } else if (id == valve::kConfigChunkReportId) {
      e = reader.add_chunk(report);
    } else if (id != valve::kConfigStartReportId) {
      error = feature_error(i, id, "not a Valve calibration report (expected 0x01 range or 0x11 config chunks)");
      return nullptr;
    }
    if (e != ParseError::none) {
      error = feature_error(i, id, to_string(e));
      return nullptr;
    }
  }
  if (!reader.empty()) {
    std::string json;
    if (!reader.inflate(json, error) || !valve::apply_config_json(json, cal, pose, error)) return nullptr;
  }
  if (!config.config_json.empty() && !valve::apply_config_json(config.config_json, cal, pose, error)) {
    return nullptr;
  }
  if (watchman != nullptr) return std::make_unique<valve::WatchmanParser>(*watchman, cal);
  return std::make_unique<valve::ImuReportParser>(info->variant, cal);
}

const DeviceProtocol* find_valve_protocol(std::string_view name) noexcept {
  for (const auto& p : valve::kProtocols) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

}  // namespace proprio::drivers::detail
