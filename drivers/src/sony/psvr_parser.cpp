#include "proprio/drivers/sony/psvr_parser.hpp"

#include "../le.hpp"

namespace proprio::drivers::sony {

using detail::le_i16;
using detail::le_u16;
using detail::le_u32;

namespace {

constexpr float kStandardGravity = 9.80665f;

// The report's (y, x, z) triple as x, y, z.
glm::vec3 yxz(const std::uint8_t* p) noexcept {
  return {static_cast<float>(le_i16(p + 2)), static_cast<float>(le_i16(p)), static_cast<float>(le_i16(p + 4))};
}

}  // namespace

void PsvrParser::reset() noexcept {
  clock_.reset();
  newest_ticks_ = 0;
  seq_.reset();
  stats_ = ParseStats{};
}

ParseError PsvrParser::parse(std::span<const std::uint8_t> report, ParsedReport& out) noexcept {
  out.count = 0;
  out.input = InputState{};
  if (report.size() < psvr::kSensorReportSize) {
    ++stats_.rejected;
    return ParseError::too_short;
  }
  if (report.size() > psvr::kSensorReportSize) {
    ++stats_.rejected;
    return ParseError::too_long;
  }
  const std::uint8_t* r = report.data();
  // The two samples of one report are ~500 us apart (OpenHMD #110); anything else is not a
  // sensor report (e.g. a control-interface reply sent to the wrong parser).
  const std::uint32_t spacing =
      (le_u32(r + psvr::kSample1 + psvr::kSampleTick) - le_u32(r + psvr::kSample0 + psvr::kSampleTick)) & 0xFFFFFFu;
  if (spacing > psvr::kMaxSampleSpacingTicks) {
    ++stats_.rejected;
    return ParseError::bad_value;
  }
  out.input.buttons = r[psvr::kButtons];
  out.input.axes[0] = static_cast<float>(le_u16(r + psvr::kProximity)) / 1023.0f;
  out.input.axes[1] = static_cast<float>(le_u16(r + psvr::kVolume)) / 65535.0f;
  out.input.valid = true;

  const SeqStep step = seq_.accept(r[psvr::kSeq]);
  if (step.is_new) stats_.lost += 2 * step.lost;
  ++stats_.reports;

  for (const std::size_t offset : {psvr::kSample0, psvr::kSample1}) {
    const std::uint8_t* p = r + offset;
    const std::uint32_t raw_tick = le_u32(p + psvr::kSampleTick) & 0xFFFFFFu;
    const std::int64_t ticks = clock_.peek_ticks(raw_tick);
    if (clock_.started() && ticks <= newest_ticks_) {
      ++stats_.duplicates;
      continue;
    }
    newest_ticks_ = clock_.update_ticks(raw_tick);
    ImuSample& s = out.samples[out.count++];
    s.t_ns = ticks_to_ns(newest_ticks_, psvr::kTickPeriod);
    s.seq = static_cast<std::uint64_t>(step.seq);
    s.gyr_radps = yxz(p + psvr::kSampleGyro) * psvr::kGyroRadpsPerCount;
    s.acc_mps2 = yxz(p + psvr::kSampleAccel) * (kStandardGravity / psvr::kAccelCountsPerG);
    s.has_mag = false;
  }
  stats_.samples += out.count;
  return ParseError::none;
}

}  // namespace proprio::drivers::sony
