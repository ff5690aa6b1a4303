// Family factory for the Valve Lighthouse IMU parsers. ParserConfig use: valve_config.hpp
// apply_parser_config (the 0x01 range reply, the 0x11 config chunks, an inflated config_json).
// The same inputs build the wired parsers (valve_imu.hpp) and the Watchman receivers' (watchman.hpp),
// and reach a running Watchman parser late (WatchmanParser::reconfigure).
#include "../families.hpp"
#include "proprio/drivers/valve/valve_config.hpp"
#include "proprio/drivers/valve/valve_imu.hpp"
#include "proprio/drivers/valve/valve_protocol.hpp"
#include "proprio/drivers/valve/watchman.hpp"

namespace proprio::drivers::detail {

std::unique_ptr<ImuParser> make_valve_parser(std::string_view name, const ParserConfig& config,
                                             std::string& error) {
  const valve::VariantInfo* info = valve::find_variant(name);
  const valve::WatchmanVariant* watchman = valve::find_watchman_variant(name);
  if (info == nullptr && watchman == nullptr) return nullptr;

  valve::ImuCalibration cal =
      info != nullptr ? valve::default_calibration(info->variant) : valve::default_watchman_calibration();
  valve::ImuPose pose;
  if (!valve::apply_parser_config(config, cal, pose, error)) return nullptr;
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
