#include "proprio/drivers/sony/ds_parser_base.hpp"

#include "ds_common.hpp"

namespace proprio::drivers::sony {

DsParserBase::DsParserBase(SonyBus bus, const DsImuCalibration* calibration, StreamLayout layout) noexcept
    : bus_(bus),
      layout_(layout),
      calibration_(calibration ? *calibration : ds_fallback_calibration()),
      scale_(ds_si_scale(calibration_)),
      has_device_calibration_(calibration != nullptr),
      clock_(layout.timestamp_bits, layout.tick_period),
      seq_(layout.seq_bits) {}

void DsParserBase::set_calibration(const DsImuCalibration& calibration) noexcept {
  calibration_ = calibration;
  scale_ = ds_si_scale(calibration);
  has_device_calibration_ = true;
}

void DsParserBase::reset() noexcept {
  clock_.reset();
  seq_.reset();
  newest_ticks_ = 0;
  stats_ = ParseStats{};
}

ParseError DsParserBase::reject(ParseError e) noexcept {
  ++stats_.rejected;
  return e;
}

ParseError DsParserBase::accept_calibration(std::span<const std::uint8_t> report,
                                            CalibrationReportKind kind) noexcept {
  DsCalibrationFields fields;
  const ParseError e = decode_ds_calibration_fields(report, kind, fields);
  if (e != ParseError::none) return reject(e);
  set_calibration(ds_calibration_from_fields(fields));
  ++stats_.reports;
  return ParseError::none;
}

ParseError DsParserBase::emit_sample(std::uint64_t raw_seq, std::uint64_t raw_ticks, const std::uint8_t* gyro,
                                     const std::uint8_t* accel, ParsedReport& out) noexcept {
  const SeqStep step = seq_.accept(raw_seq);
  if (step.is_new) stats_.lost += step.lost;

  const std::int64_t ticks = clock_.peek_ticks(raw_ticks);
  const bool is_new = !clock_.started() || ticks > newest_ticks_;
  ++stats_.reports;
  if (!is_new) {
    ++stats_.duplicates;  // the IMU did not produce a new sample since the last report
    return ParseError::none;
  }
  newest_ticks_ = clock_.update_ticks(raw_ticks);
  ImuSample& s = out.samples[0];
  s.t_ns = ticks_to_ns(newest_ticks_, layout_.tick_period);
  s.seq = static_cast<std::uint64_t>(step.seq);
  sony_detail::ds_imu_to_si(gyro, accel, scale_, s);
  out.count = 1;
  ++stats_.samples;
  return ParseError::none;
}

}  // namespace proprio::drivers::sony
