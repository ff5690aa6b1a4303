#include "proprio/drivers/sony/psmove_parser.hpp"

#include <algorithm>

#include "../le.hpp"
#include "psmove_pack.hpp"

namespace proprio::drivers::sony {

using detail::le_i16;
using detail::le_u16;

namespace {

float battery_level(std::uint8_t b) noexcept {
  if (b <= 5) return static_cast<float>(b) / 5.0f;
  if (b == 0xEF) return 1.0f;  // charged, on USB
  return -1.0f;                // 0xEE charging: level unknown
}

// One sample's accel/gyro (three values each at `acc`/`gyr`) to SI.
void to_si(const std::uint8_t* acc, const std::uint8_t* gyr, bool offset_binary, const PsMoveImuCalibration& c,
           ImuSample& s) noexcept {
  for (int axis = 0; axis < 3; ++axis) {
    const auto i = static_cast<std::size_t>(axis);
    const int a = offset_binary ? le_u16(acc + 2 * i) - psmove::kZcm1ZeroOffset : le_i16(acc + 2 * i);
    const int g = offset_binary ? le_u16(gyr + 2 * i) - psmove::kZcm1ZeroOffset : le_i16(gyr + 2 * i);
    s.acc_mps2[axis] = (static_cast<float>(a) - c.accel_bias[i]) * c.accel_scale[i];
    s.gyr_radps[axis] = (static_cast<float>(g) - c.gyro_bias[i]) * c.gyro_scale[i];
  }
}

}  // namespace

namespace {
std::int64_t nominal_report_ticks(PsMoveModel model) noexcept {
  const std::int64_t ns = model == PsMoveModel::zcm1 ? psmove::kNominalReportNsZcm1 : psmove::kNominalReportNsZcm2;
  return ns * psmove::kTickPeriod.ticks_den / psmove::kTickPeriod.ns_num;
}
}  // namespace

PsMoveParser::PsMoveParser(PsMoveModel model) noexcept
    : model_(model), calibration_(psmove_nominal_calibration(model)), assembler_(model),
      nominal_report_ticks_(nominal_report_ticks(model)) {}

PsMoveParser::PsMoveParser(PsMoveModel model, const PsMoveImuCalibration& calibration) noexcept
    : model_(model), calibration_(calibration), has_device_calibration_(true), assembler_(model),
      nominal_report_ticks_(nominal_report_ticks(model)) {}

void PsMoveParser::reset() noexcept {
  started_ = false;
  newest_ticks_ = 0;
  newest_ns_ = 0;
  half_frame_ns_ = psmove::kNominalHalfFrameNs;
  seq_.reset();
  assembler_.reset();
  stats_ = ParseStats{};
}

ParseError PsMoveParser::reject(ParseError e) noexcept {
  ++stats_.rejected;
  return e;
}

ParseError PsMoveParser::parse_calibration_block(std::span<const std::uint8_t> report) noexcept {
  // Decode into a copy first so a bad block leaves the assembler as it was.
  PsMoveCalibrationAssembler next = assembler_;
  if (const ParseError e = next.add_block(report); e != ParseError::none) return reject(e);
  if (next.complete()) {
    PsMoveImuCalibration c;
    if (const ParseError e = next.decode(c); e != ParseError::none) return reject(e);
    calibration_ = c;
    has_device_calibration_ = true;
  }
  assembler_ = next;
  ++stats_.reports;
  return ParseError::none;
}

ParseError PsMoveParser::parse(std::span<const std::uint8_t> report, ParsedReport& out) noexcept {
  out.count = 0;
  out.input = InputState{};
  if (report.empty()) return reject(ParseError::too_short);
  if (report[0] == kPsMoveCalibrationId) return parse_calibration_block(report);
  if (report[0] != psmove::kInputReportId) return reject(ParseError::wrong_report_id);
  if (report.size() < psmove::kInputReportSize) return reject(ParseError::too_short);
  if (report.size() > psmove::kInputReportSize) return reject(ParseError::too_long);

  const std::uint8_t* r = report.data();
  const bool zcm1 = model_ == PsMoveModel::zcm1;
  InputState& in = out.input;
  in.buttons = (static_cast<std::uint32_t>(r[1]) << 24) | (static_cast<std::uint32_t>(r[2]) << 16) |
               (static_cast<std::uint32_t>(r[3]) << 8) | (r[4] & 0xF0u);
  in.axes[2] = static_cast<float>(zcm1 ? r[psmove::kTrigger2] : r[psmove::kTrigger1]) / 255.0f;
  in.battery = battery_level(r[psmove::kBattery]);
  in.valid = true;

  const SeqStep step = seq_.accept(r[psmove::kSeq] & 0x0Fu);
  const std::uint16_t raw_ticks =
      zcm1 ? static_cast<std::uint16_t>((r[psmove::kTimestampHigh] << 8) | r[psmove::kTimestampLow])
           : static_cast<std::uint16_t>((r[psmove::kZcm2TimestampHigh] << 8) | r[psmove::kZcm2TimestampLow]);
  const std::uint64_t per_report = zcm1 ? 2 : 1;
  ++stats_.reports;

  // The 16-bit timestamp wraps every ~65 ms, i.e. within a few lost reports. The sequence
  // number says how many reports passed, so pick the number of wraps that brings the tick
  // step closest to that many report periods.
  std::int64_t ticks = raw_ticks;
  const bool first = !started_;
  if (started_) {
    const std::int64_t step_ticks = (raw_ticks - newest_ticks_) & 0xFFFF;
    std::int64_t wraps = 0;
    if (step.is_new) {
      const std::int64_t expected = static_cast<std::int64_t>(step.lost + 1) * nominal_report_ticks_;
      wraps = std::max<std::int64_t>(0, (expected - step_ticks + 0x8000) / 0x10000);
    } else if (step_ticks == 0 || step_ticks >= 0x8000) {
      stats_.duplicates += per_report;  // the same (or an older) report again
      return ParseError::none;
    }
    if (step_ticks == 0 && wraps == 0) {
      stats_.duplicates += per_report;
      return ParseError::none;
    }
    ticks = newest_ticks_ + step_ticks + wraps * 0x10000;
  }
  if (step.is_new) stats_.lost += step.lost * per_report;
  const std::int64_t t_ns = ticks_to_ns(ticks, psmove::kTickPeriod);
  if (!first) {
    // The half-frame spacing follows the real report period (over any lost reports).
    const std::int64_t reports = static_cast<std::int64_t>(step.is_new ? step.lost + 1 : 1);
    const std::int64_t half = (t_ns - newest_ns_) / (2 * reports);
    if (half >= 1'000'000 && half <= 50'000'000) half_frame_ns_ = half;
  }
  started_ = true;
  newest_ticks_ = ticks;

  if (zcm1) {
    const std::array<int, 3> mag = sony_detail::unpack_mag(r + psmove::kTempMag);
    ImuSample& older = out.samples[0];
    ImuSample& newer = out.samples[1];
    to_si(r + psmove::kAccel1, r + psmove::kGyro1, true, calibration_, older);
    to_si(r + psmove::kAccel2, r + psmove::kGyro2, true, calibration_, newer);
    newer.t_ns = t_ns;
    older.t_ns = first ? t_ns - half_frame_ns_ : std::max(t_ns - half_frame_ns_, newest_ns_ + 1);
    for (ImuSample* s : {&older, &newer}) {
      s->seq = static_cast<std::uint64_t>(step.seq);
      s->has_mag = true;  // one magnetometer reading per report, shared by both half-frames
      for (int axis = 0; axis < 3; ++axis)
        s->mag_uT[axis] = static_cast<float>(mag[static_cast<std::size_t>(axis)]) * psmove::kMagMicroteslaPerCount;
    }
    out.count = 2;
  } else {
    ImuSample& s = out.samples[0];
    to_si(r + psmove::kAccel1, r + psmove::kGyro1, false, calibration_, s);
    s.t_ns = t_ns;
    s.seq = static_cast<std::uint64_t>(step.seq);
    s.has_mag = false;
    out.count = 1;
  }
  newest_ns_ = t_ns;
  stats_.samples += out.count;
  return ParseError::none;
}

}  // namespace proprio::drivers::sony
