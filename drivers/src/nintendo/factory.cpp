// Family factory for the Joy-Con parsers. ParserConfig::feature_reports may hold the factory
// IMU calibration either as a subcommand-0x10 reply (report 0x21 reading SPI 0x6020) or as the
// raw 24 SPI bytes; other 0x21 replies are skipped, so a whole reply log can be passed. Without
// one the nominal coefficients are used (origin 0, 0x4000 / 0x343b), as hid-nintendo does when
// its SPI read fails.
#include <cstdio>

#include "../families.hpp"
#include "proprio/drivers/nintendo/joycon.hpp"
#include "proprio/drivers/nintendo/joycon_protocol.hpp"

namespace proprio::drivers::detail {

std::unique_ptr<ImuParser> make_nintendo_parser(std::string_view name, const ParserConfig& config,
                                                std::string& error) {
  using namespace nintendo;
  Side side;
  if (name == "joycon-left") {
    side = Side::left;
  } else if (name == "joycon-right") {
    side = Side::right;
  } else {
    return nullptr;
  }
  ImuFactoryCal cal;
  for (std::size_t i = 0; i < config.feature_reports.size(); ++i) {
    const auto& r = config.feature_reports[i];
    ParseError e = ParseError::none;
    if (r.size() == kImuCalSize) {
      e = decode_imu_cal(r, cal);
    } else if (!r.empty() && r[0] == kSubcommandReplyId) {
      e = decode_imu_cal_reply(r, cal);
      if (e == ParseError::bad_value) continue;  // a reply to another subcommand
    } else {
      e = ParseError::wrong_report_id;
    }
    if (e != ParseError::none) {
      char line[160];
      std::snprintf(line, sizeof line,
                    "calibration report %zu: %s (expected a 0x21 SPI-read reply of 0x6020 or 24 raw bytes)", i + 1,
                    to_string(e));
      error = line;
      return nullptr;
    }
  }
  if (!config.config_json.empty()) {
    error = "Joy-Con parsers take no JSON config (pass the 0x21 SPI reply with --feature)";
    return nullptr;
  }
  return std::make_unique<JoyconParser>(side, cal);
}

const DeviceProtocol* find_nintendo_protocol(std::string_view name) noexcept {
  for (const auto& p : nintendo::kProtocols) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

}  // namespace proprio::drivers::detail
