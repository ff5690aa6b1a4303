// Family factory for the Sony parsers: DualShock 4, DualSense, PS Move, PS VR.
// Config: ParserConfig::feature_reports may hold the calibration feature reports the
// start-up sequence read (DS4 0x02 / 0x05, DualSense 0x05, Move 0x10 blocks). Without them
// the parser starts on nominal scales and still accepts the reports later through parse().
#include <array>
#include <memory>
#include <string>

#include "../families.hpp"
#include "proprio/drivers/sony/ds4_parser.hpp"
#include "proprio/drivers/sony/dualsense_parser.hpp"
#include "proprio/drivers/sony/psmove_parser.hpp"
#include "proprio/drivers/sony/psvr_parser.hpp"
#include "proprio/drivers/sony/sony_protocols.hpp"

namespace proprio::drivers::detail {

namespace {

std::string hex_byte(std::uint8_t b) {
  constexpr char kHex[] = "0123456789abcdef";
  return std::string{'0', 'x', kHex[b >> 4], kHex[b & 0xF]};
}

bool has_device_calibration(const ImuParser& parser) {
  if (const auto* p = dynamic_cast<const sony::Ds4Parser*>(&parser)) return p->has_device_calibration();
  if (const auto* p = dynamic_cast<const sony::DualSenseParser*>(&parser)) return p->has_device_calibration();
  if (const auto* p = dynamic_cast<const sony::PsMoveParser*>(&parser)) return p->has_device_calibration();
  return true;
}

// Identification replies the start-up also reads (firmware 0xA3 / 0x20, MAC 0x12, pairing
// 0x09, devices.md): they carry no calibration, so the parser is not asked about them.
bool is_info_report(std::string_view name, std::uint8_t id) {
  if (name.rfind("ds4", 0) == 0) return id == 0xa3 || id == 0x12;
  if (name.rfind("dualsense", 0) == 0) return id == 0x20 || id == 0x09;
  return false;
}

// Feeds every configured feature report through the parser; the first bad one is an error,
// and so is a set of reports that does not complete the calibration.
bool feed_config(ImuParser& parser, std::string_view name, const ParserConfig& config, std::string& error) {
  if (config.feature_reports.empty()) return true;
  for (std::size_t i = 0; i < config.feature_reports.size(); ++i) {
    const auto& report = config.feature_reports[i];
    if (!report.empty() && is_info_report(name, report[0])) continue;
    ParsedReport scratch;
    const ParseError e = parser.parse(report, scratch);
    if (e != ParseError::none) {
      error = std::string(name) + ": feature report " + std::to_string(i + 1) + " (id " +
              (report.empty() ? std::string("none") : hex_byte(report[0])) + ") rejected: " + to_string(e);
      return false;
    }
  }
  if (!has_device_calibration(parser)) {
    error = std::string(name) + ": the feature reports given do not contain a complete IMU calibration";
    return false;
  }
  parser.reset();  // the calibration stays; stream state and counters start afresh
  return true;
}

std::unique_ptr<ImuParser> make(std::string_view name) {
  using namespace sony;
  if (name == "ds4-usb") return std::make_unique<Ds4Parser>(SonyBus::usb);
  if (name == "ds4-bt") return std::make_unique<Ds4Parser>(SonyBus::bluetooth);
  if (name == "dualsense-usb") return std::make_unique<DualSenseParser>(SonyBus::usb);
  if (name == "dualsense-bt") return std::make_unique<DualSenseParser>(SonyBus::bluetooth);
  if (name == "psmove-zcm1") return std::make_unique<PsMoveParser>(PsMoveModel::zcm1);
  if (name == "psmove-zcm2") return std::make_unique<PsMoveParser>(PsMoveModel::zcm2);
  if (name == "psvr") return std::make_unique<PsvrParser>();
  return nullptr;
}

}  // namespace

std::unique_ptr<ImuParser> make_sony_parser(std::string_view name, const ParserConfig& config, std::string& error) {
  std::unique_ptr<ImuParser> parser = make(name);
  if (!parser) return nullptr;
  if (name == "psvr") {
    // The PS VR's 0x86 pages arrive on the control interface and are not needed to scale
    // the sensor stream (Monado uses fixed scales); they are decoded by psvr_calibration.hpp.
    return parser;
  }
  if (!feed_config(*parser, name, config, error)) return nullptr;
  return parser;
}

const DeviceProtocol* find_sony_protocol(std::string_view name) noexcept {
  for (const DeviceProtocol& p : sony::protocols::kSonyProtocols) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

}  // namespace proprio::drivers::detail
