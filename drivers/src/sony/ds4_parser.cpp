#include "proprio/drivers/sony/ds4_parser.hpp"

#include "ds_common.hpp"
#include "proprio/drivers/sony/sony_crc.hpp"

namespace proprio::drivers::sony {

using detail::le_u16;

namespace {

// Battery per hid-playstation: 0..10 in steps of 10 %, 11 = full on cable.
float ds4_battery(std::uint8_t status) noexcept {
  const int level = status & 0x0F;
  if (level >= 10) return 1.0f;
  return static_cast<float>(level * 10 + 5) / 100.0f;
}

void fill_input(const std::uint8_t* c, InputState& in) noexcept {
  in.buttons = static_cast<std::uint32_t>(c[ds4::kButtons]) |
               (static_cast<std::uint32_t>(c[ds4::kButtons + 1]) << 8) |
               (static_cast<std::uint32_t>(c[ds4::kButtons + 2] & 0x03u) << 16);
  in.axes[0] = sony_detail::stick_axis(c[ds4::kSticks + 0]);
  in.axes[1] = sony_detail::stick_axis(c[ds4::kSticks + 1]);
  in.axes[2] = sony_detail::trigger_axis(c[ds4::kTriggers + 1]);
  in.axes[3] = sony_detail::trigger_axis(c[ds4::kTriggers + 0]);
  in.axes[4] = sony_detail::stick_axis(c[ds4::kSticks + 2]);
  in.axes[5] = sony_detail::stick_axis(c[ds4::kSticks + 3]);
  in.valid = true;
}

}  // namespace

Ds4Parser::Ds4Parser(SonyBus bus) noexcept
    : DsParserBase(bus, nullptr, {ds4::kTimestampBits, ds4::kTickPeriod, ds4::kCounterBits}) {}

Ds4Parser::Ds4Parser(SonyBus bus, const DsImuCalibration& calibration) noexcept
    : DsParserBase(bus, &calibration, {ds4::kTimestampBits, ds4::kTickPeriod, ds4::kCounterBits}) {}

ParseError Ds4Parser::parse(std::span<const std::uint8_t> report, ParsedReport& out) noexcept {
  out.count = 0;
  out.input = InputState{};
  if (report.empty()) return reject(ParseError::too_short);
  const std::uint8_t id = report[0];

  if (bus() == SonyBus::usb) {
    if (id == kDs4CalibrationUsbId) return accept_calibration(report, CalibrationReportKind::ds4_usb);
    if (id != ds4::kUsbReportId) return reject(ParseError::wrong_report_id);
    if (report.size() < ds4::kUsbReportSize) return reject(ParseError::too_short);
    if (report.size() > ds4::kUsbReportSize) return reject(ParseError::too_long);
    return parse_imu_report(report, ds4::kUsbCommonOffset, out);
  }

  // Bluetooth.
  if (id == kDs4CalibrationBtId) return accept_calibration(report, CalibrationReportKind::ds4_bt);
  if (id == ds4::kBtMinimalReportId) {
    // Sticks, buttons and triggers at the same offsets as the common block; no IMU data.
    if (report.size() < ds4::kBtMinimalReportSize) return reject(ParseError::too_short);
    if (report.size() > ds4::kBtMinimalReportSize) return reject(ParseError::too_long);
    fill_input(report.data() + 1, out.input);
    ++stats_.reports;
    return ParseError::none;
  }
  if (id != ds4::kBtReportId) return reject(ParseError::wrong_report_id);
  if (report.size() < ds4::kBtReportSize) return reject(ParseError::too_short);
  if (report.size() > ds4::kBtReportSize) return reject(ParseError::too_long);
  if (!crc32_matches(kCrcSeedInput, report)) return reject(ParseError::bad_crc);
  return parse_imu_report(report, ds4::kBtCommonOffset, out);
}

ParseError Ds4Parser::parse_imu_report(std::span<const std::uint8_t> report, std::size_t common,
                                       ParsedReport& out) noexcept {
  const std::uint8_t* c = report.data() + common;
  fill_input(c, out.input);
  out.input.battery = ds4_battery(c[ds4::kStatus]);

  // buttons[2] bits 2..7 count reports.
  return emit_sample(c[ds4::kButtons + 2] >> 2, le_u16(c + ds4::kTimestamp), c + ds4::kGyro, c + ds4::kAccel, out);
}

}  // namespace proprio::drivers::sony
