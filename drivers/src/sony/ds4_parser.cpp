#include "proprio/drivers/sony/ds4_parser.hpp"

#include "ds_common.hpp"
#include "proprio/drivers/sony/sony_crc.hpp"

namespace proprio::drivers::sony {

using sony_detail::le_u16;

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

Ds4Parser::Ds4Parser(SonyBus bus) noexcept : Ds4Parser(bus, ds_fallback_calibration()) {
  has_device_calibration_ = false;
}

Ds4Parser::Ds4Parser(SonyBus bus, const DsImuCalibration& calibration) noexcept
    : bus_(bus), calibration_(calibration), scale_(ds_si_scale(calibration)), has_device_calibration_(true) {}

void Ds4Parser::set_calibration(const DsImuCalibration& calibration) noexcept {
  calibration_ = calibration;
  scale_ = ds_si_scale(calibration);
  has_device_calibration_ = true;
}

void Ds4Parser::reset() noexcept {
  clock_.reset();
  counter_.reset();
  newest_ticks_ = 0;
  stats_ = ParseStats{};
}

ParseError Ds4Parser::reject(ParseError e) noexcept {
  ++stats_.rejected;
  return e;
}

ParseError Ds4Parser::parse(std::span<const std::uint8_t> report, ParsedReport& out) noexcept {
  out.count = 0;
  out.input = InputState{};
  if (report.empty()) return reject(ParseError::too_short);
  const std::uint8_t id = report[0];

  if (bus_ == SonyBus::usb) {
    if (id == kDs4CalibrationUsbId) {
      DsCalibrationFields fields;
      const ParseError e = decode_ds_calibration_fields(report, CalibrationReportKind::ds4_usb, fields);
      if (e != ParseError::none) return reject(e);
      set_calibration(ds_calibration_from_fields(fields));
      ++stats_.reports;
      return ParseError::none;
    }
    if (id != ds4::kUsbReportId) return reject(ParseError::wrong_report_id);
    if (report.size() < ds4::kUsbReportSize) return reject(ParseError::too_short);
    if (report.size() > ds4::kUsbReportSize) return reject(ParseError::too_long);
    return parse_imu_report(report, ds4::kUsbCommonOffset, out);
  }

  // Bluetooth.
  if (id == kDs4CalibrationBtId) {
    DsCalibrationFields fields;
    const ParseError e = decode_ds_calibration_fields(report, CalibrationReportKind::ds4_bt, fields);
    if (e != ParseError::none) return reject(e);
    set_calibration(ds_calibration_from_fields(fields));
    ++stats_.reports;
    return ParseError::none;
  }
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

  const SeqStep step = counter_.accept(c[ds4::kButtons + 2] >> 2);
  if (step.is_new) stats_.lost += step.lost;

  const std::uint16_t raw_ticks = le_u16(c + ds4::kTimestamp);
  const std::int64_t ticks = clock_.peek_ticks(raw_ticks);
  const bool is_new = !clock_.started() || ticks > newest_ticks_;
  ++stats_.reports;
  if (!is_new) {
    ++stats_.duplicates;  // the IMU did not produce a new sample since the last report
    return ParseError::none;
  }
  newest_ticks_ = clock_.update_ticks(raw_ticks);
  ImuSample& s = out.samples[0];
  s.t_ns = ticks_to_ns(newest_ticks_, ds4::kTickPeriod);
  s.seq = static_cast<std::uint64_t>(step.seq);
  sony_detail::ds_imu_to_si(c + ds4::kGyro, c + ds4::kAccel, scale_, s);
  out.count = 1;
  ++stats_.samples;
  return ParseError::none;
}

}  // namespace proprio::drivers::sony
