#include "proprio/drivers/sony/dualsense_parser.hpp"

#include <algorithm>

#include "ds_common.hpp"
#include "proprio/drivers/sony/sony_crc.hpp"

namespace proprio::drivers::sony {

using detail::le_u32;

namespace {

// hid-playstation: charging status in the high nibble; level in the low nibble, x10 % + 5.
float dualsense_battery(std::uint8_t status) noexcept {
  const int level = status & 0x0F;
  const int charging = status >> 4;
  if (charging == 0x2) return 1.0f;  // charging complete
  return static_cast<float>(std::min(level * 10 + 5, 100)) / 100.0f;
}

}  // namespace

DualSenseParser::DualSenseParser(SonyBus bus) noexcept
    : DsParserBase(bus, nullptr, {dualsense::kTimestampBits, dualsense::kTickPeriod, dualsense::kSeqBits}) {}

DualSenseParser::DualSenseParser(SonyBus bus, const DsImuCalibration& calibration) noexcept
    : DsParserBase(bus, &calibration, {dualsense::kTimestampBits, dualsense::kTickPeriod, dualsense::kSeqBits}) {}

ParseError DualSenseParser::parse(std::span<const std::uint8_t> report, ParsedReport& out) noexcept {
  out.count = 0;
  out.input = InputState{};
  if (report.empty()) return reject(ParseError::too_short);
  const std::uint8_t id = report[0];

  if (id == kDualSenseCalibrationId) {
    return accept_calibration(report, bus() == SonyBus::usb ? CalibrationReportKind::dualsense_usb
                                                            : CalibrationReportKind::dualsense_bt);
  }
  if (bus() == SonyBus::usb) {
    if (id != dualsense::kUsbReportId) return reject(ParseError::wrong_report_id);
    if (report.size() < dualsense::kUsbReportSize) return reject(ParseError::too_short);
    if (report.size() > dualsense::kUsbReportSize) return reject(ParseError::too_long);
    return parse_imu_report(report, dualsense::kUsbCommonOffset, out);
  }
  if (id == dualsense::kBtSimpleReportId) {
    if (report.size() < dualsense::kBtSimpleReportSize) return reject(ParseError::too_short);
    if (report.size() > dualsense::kBtSimpleReportSize) return reject(ParseError::too_long);
    ++stats_.reports;  // valid, but carries no IMU data: read feature 0x05 to get full reports
    return ParseError::none;
  }
  if (id != dualsense::kBtReportId) return reject(ParseError::wrong_report_id);
  if (report.size() < dualsense::kBtReportSize) return reject(ParseError::too_short);
  if (report.size() > dualsense::kBtReportSize) return reject(ParseError::too_long);
  if (!crc32_matches(kCrcSeedInput, report)) return reject(ParseError::bad_crc);
  return parse_imu_report(report, dualsense::kBtCommonOffset, out);
}

ParseError DualSenseParser::parse_imu_report(std::span<const std::uint8_t> report, std::size_t common,
                                             ParsedReport& out) noexcept {
  const std::uint8_t* c = report.data() + common;
  InputState& in = out.input;
  in.buttons = static_cast<std::uint32_t>(c[dualsense::kButtons]) |
               (static_cast<std::uint32_t>(c[dualsense::kButtons + 1]) << 8) |
               (static_cast<std::uint32_t>(c[dualsense::kButtons + 2] & 0x07u) << 16);
  in.axes[0] = sony_detail::stick_axis(c[dualsense::kSticks + 0]);
  in.axes[1] = sony_detail::stick_axis(c[dualsense::kSticks + 1]);
  in.axes[2] = sony_detail::trigger_axis(c[dualsense::kTriggers + 1]);
  in.axes[3] = sony_detail::trigger_axis(c[dualsense::kTriggers + 0]);
  in.axes[4] = sony_detail::stick_axis(c[dualsense::kSticks + 2]);
  in.axes[5] = sony_detail::stick_axis(c[dualsense::kSticks + 3]);
  in.battery = dualsense_battery(c[dualsense::kStatus]);
  in.valid = true;

  return emit_sample(c[dualsense::kSeq], le_u32(c + dualsense::kTimestamp), c + dualsense::kGyro,
                     c + dualsense::kAccel, out);
}

}  // namespace proprio::drivers::sony
