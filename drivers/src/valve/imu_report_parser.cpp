#include <array>
#include <utility>

#include <glm/trigonometric.hpp>

#include "proprio/drivers/valve/valve_imu.hpp"

#include "../le.hpp"

namespace proprio::drivers::valve {

namespace {

constexpr float kStandardGravity = 9.80665f;

using detail::le_i16;
using detail::le_u32;

struct RawSlot {
  std::int16_t acc[3];
  std::int16_t gyr[3];
  std::uint32_t ticks;
  std::uint8_t seq;
};

RawSlot read_slot(const std::uint8_t* p) noexcept {
  RawSlot s{};
  for (int i = 0; i < 3; ++i) {
    s.acc[i] = le_i16(p + 2 * i);
    s.gyr[i] = le_i16(p + 6 + 2 * i);
  }
  s.ticks = le_u32(p + 12);
  s.seq = p[16];
  return s;
}

// Axis flips from Monado as devices.md quotes them (Vive: y,z negated; Index: x'=-y, y'=-x, z'=-z).
constexpr std::array<VariantInfo, 3> kVariants{{
    {Variant::vive_hmd, "vive-hmd", "HTC Vive HMD", 0x28de, 0x2000, 1, 1, 48'000, true, {0, 1, 2}, {1, -1, -1}},
    {Variant::index_hmd, "index-hmd", "Valve Index HMD", 0x28de, 0x2300, 1, 1, 48'000, true, {1, 0, 2}, {-1, -1, -1}},
    {Variant::index_controller, "index-controller", "Valve Index controller (USB cable)", 0x28de, 0x2300, 3,
     2, 192'773, false, {0, 1, 2}, {1, 1, 1}},
}};

}  // namespace

const VariantInfo* find_variant(std::string_view name) noexcept {
  for (const auto& v : kVariants) {
    if (v.name == name) return &v;
  }
  return nullptr;
}

const VariantInfo& variant_info(Variant v) noexcept { return kVariants[static_cast<std::size_t>(v)]; }

float gyro_range_radps_for_code(std::uint8_t code) noexcept {
  return glm::radians(static_cast<float>(250 << (code & 3)));
}

float accel_range_mps2_for_code(std::uint8_t code) noexcept {
  return static_cast<float>(2 << (code & 3)) * kStandardGravity;
}

ImuCalibration default_calibration(Variant v) noexcept {
  const VariantInfo& info = variant_info(v);
  ImuCalibration cal;
  cal.gyro_range_radps = gyro_range_radps_for_code(info.default_gyro_code);
  cal.acc_range_mps2 = accel_range_mps2_for_code(info.default_accel_code);
  return cal;
}

ImuReportParser::ImuReportParser(Variant variant, const ImuCalibration& calibration) noexcept
    : variant_(variant), calibration_(calibration), scaler_(calibration) {}

void ImuReportParser::reset() noexcept {
  ticks_.reset();
  first_report_seen_ = false;
  stream_started_ = false;
  newest_ticks_ = 0;
  epoch_offset_ns_ = 0;
  last_t_ns_ = 0;
  last_seq_ = 0;
  seq64_ = 0;
  stats_ = {};
}

ParseError ImuReportParser::parse(std::span<const std::uint8_t> report, ParsedReport& out) noexcept {
  out.count = 0;
  out.input = {};
  ParseError error = ParseError::none;
  if (report.empty()) {
    error = ParseError::too_short;
  } else if (report[0] != kImuReportId) {
    error = ParseError::wrong_report_id;
  } else if (report.size() < kImuReportSize) {
    error = ParseError::too_short;
  } else if (report.size() > kImuReportSize) {
    error = ParseError::too_long;
  }
  if (error != ParseError::none) {
    ++stats_.rejected;
    return error;
  }

  RawSlot slots[kImuSlots];
  for (std::size_t i = 0; i < kImuSlots; ++i) slots[i] = read_slot(report.data() + 1 + i * kImuSlotSize);
  ++stats_.reports;

  if (!first_report_seen_) {
    first_report_seen_ = true;
    // Count distinct samples in the stale ring (repeats within a report are possible).
    std::uint64_t distinct = 0;
    for (std::size_t i = 0; i < kImuSlots; ++i) {
      bool seen = false;
      for (std::size_t j = 0; j < i; ++j) seen = seen || (slots[j].seq == slots[i].seq && slots[j].ticks == slots[i].ticks);
      distinct += seen ? 0 : 1;
    }
    stats_.stale += distinct;
    return ParseError::none;
  }

  // Unwrap every slot against the newest accepted tick (or the first slot when starting), then
  // visit them oldest first: the ring order is not the time order.
  TickUnwrapper ticks = ticks_;
  std::int64_t t[kImuSlots];
  std::size_t order[kImuSlots];
  auto unwrap_and_order = [&] {
    if (!ticks.started()) ticks.update_ticks(slots[0].ticks);
    for (std::size_t i = 0; i < kImuSlots; ++i) {
      t[i] = ticks.peek_ticks(slots[i].ticks);
      order[i] = i;
    }
    for (std::size_t i = 1; i < kImuSlots; ++i) {
      for (std::size_t j = i; j > 0 && t[order[j]] < t[order[j - 1]]; --j) std::swap(order[j], order[j - 1]);
    }
  };
  unwrap_and_order();
  bool restarted = false;
  std::int64_t epoch_offset_ns = epoch_offset_ns_;
  if (stream_started_ && t[order[kImuSlots - 1]] < newest_ticks_ - kRestartTicks) {
    // The device clock restarted: unwrap afresh and continue time one period after the last sample.
    ticks.reset();
    unwrap_and_order();
    const std::int64_t period_ns = ticks_to_ns(variant_info(variant_).nominal_period_ticks, ticks.period());
    epoch_offset_ns = last_t_ns_ + period_ns - ticks_to_ns(t[order[0]], ticks.period());
    restarted = true;
  }

  for (std::size_t k = 0; k < kImuSlots; ++k) {
    const std::size_t i = order[k];
    const bool continuing = stream_started_ && !restarted;
    if (continuing && t[i] <= newest_ticks_) {
      ++stats_.duplicates;
      continue;
    }
    const RawSlot& s = slots[i];
    if (restarted) {
      seq64_ += 1;  // the gap across a restart is unknown; count no loss
      restarted = false;
    } else if (stream_started_) {
      // Forward step of the 8-bit sequence; ticks already said this sample is newer.
      const auto step = static_cast<std::uint8_t>(s.seq - last_seq_);
      const std::uint64_t forward = step == 0 ? 1 : step;
      stats_.lost += forward - 1;
      seq64_ += forward;
    } else {
      seq64_ = s.seq;
    }
    stream_started_ = true;
    newest_ticks_ = t[i];
    last_seq_ = s.seq;
    ticks.update_ticks(s.ticks);

    ImuSample& sample = out.samples[out.count++];
    sample.t_ns = ticks_to_ns(t[i], ticks.period()) + epoch_offset_ns;
    last_t_ns_ = sample.t_ns;
    sample.seq = seq64_;
    scaler_.apply(glm::vec3(s.acc[0], s.acc[1], s.acc[2]), glm::vec3(s.gyr[0], s.gyr[1], s.gyr[2]), sample);
  }
  ticks_ = ticks;
  epoch_offset_ns_ = epoch_offset_ns;
  stats_.samples += out.count;
  return ParseError::none;
}

}  // namespace proprio::drivers::valve
