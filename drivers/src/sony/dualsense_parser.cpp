#include "proprio/drivers/sony/dualsense_parser.hpp"

#include <algorithm>

#include "ds_common.hpp"
#include "proprio/drivers/sony/sony_crc.hpp"

namespace proprio::drivers::sony {

using sony_detail::le_u32;

namespace {

// hid-playstation: charging status in the high nibble; level in the low nibble, x10 % + 5.
float dualsense_battery(std::uint8_t status) noexcept {
  const int level = status & 0x0F;
  const int charging = status >> 4;
  if (charging == 0x2) return 1.0f;  // charging complete
  return static_cast<float>(std::min(level * 10 + 5, 100)) / 100.0f;
}

}  // namespace

DualSenseParser::DualSenseParser(SonyBus bus) noexcept : DualSenseParser(bus, ds_fallback_calibration()) {
  has_device_calibration_ = false;
}

DualSenseParser::DualSenseParser(SonyBus bus, const DsImuCalibration& calibration) noexcept
    : bus_(bus), calibration_(calibration), scale_(ds_si_scale(calibration)), has_device_calibration_(true) {}

void DualSenseParser::set_calibration(const DsImuCalibration& calibration) noexcept {
  calibration_ = calibration;
  scale_ = ds_si_scale(calibration);
  has_device_calibration_ = true;
}

void DualSenseParser::reset() noexcept {
  clock_.reset();
  newest_ticks_ = 0;
  seq_.reset();
  stats_ = ParseStats{};
}

ParseError DualSenseParser::reject(ParseError e) noexcept {
  ++stats_.rejected;
  return e;
}

ParseError DualSenseParser::parse(std::span<const std::uint8_t> report, ParsedReport& out) noexcept {
  out.count = 0;
  out.input = InputState{};
  if (report.empty()) return reject(ParseError::too_short);
  const std::uint8_t id = report[0];

  if (id == kDualSenseCalibrationId) {
    const auto kind = bus_ == SonyBus::usb ? CalibrationReportKind::dualsense_usb : CalibrationReportKind::dualsense_bt;
    DsCalibrationFields fields;
    const ParseError e = decode_ds_calibration_fields(report, kind, fields);
    if (e != ParseError::none) return reject(e);
    set_calibration(ds_calibration_from_fields(fields));
    ++stats_.reports;
    return ParseError::none;
  }
  if (bus_ == SonyBus::usb) {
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

  const SeqStep step = seq_.accept(c[dualsense::kSeq]);
  if (step.is_new) stats_.lost += step.lost;

  const std::uint32_t raw_ticks = le_u32(c + dualsense::kTimestamp);
  const std::int64_t ticks = clock_.peek_ticks(raw_ticks);
  const bool is_new = !clock_.started() || ticks > newest_ticks_;
  ++stats_.reports;
  if (!is_new) {
    ++stats_.duplicates;
    return ParseError::none;
  }
  newest_ticks_ = clock_.update_ticks(raw_ticks);
  ImuSample& s = out.samples[0];
  s.t_ns = ticks_to_ns(newest_ticks_, dualsense::kTickPeriod);
  s.seq = static_cast<std::uint64_t>(step.seq);
  sony_detail::ds_imu_to_si(c + dualsense::kGyro, c + dualsense::kAccel, scale_, s);
  out.count = 1;
  ++stats_.samples;
  return ParseError::none;
}

}  // namespace proprio::drivers::sony
