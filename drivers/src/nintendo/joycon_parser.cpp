#include <glm/trigonometric.hpp>

#include "proprio/drivers/nintendo/joycon.hpp"

#include "../le.hpp"

namespace proprio::drivers::nintendo {

namespace {

constexpr float kStandardGravity = 9.80665f;

using detail::le_i16;

// 12-bit stick pair packed in 3 bytes: x = b0 | (b1 & 0xf) << 8, y = b1 >> 4 | b2 << 4.
float stick_axis(int raw12) noexcept { return static_cast<float>(raw12 - 2048) / 2048.0f; }

}  // namespace

ParseError decode_imu_cal(std::span<const std::uint8_t> b, ImuFactoryCal& cal) noexcept {
  if (b.size() < kImuCalSize) return ParseError::too_short;
  ImuFactoryCal c;
  for (std::size_t i = 0; i < 3; ++i) {
    c.acc_origin[i] = le_i16(&b[2 * i]);
    c.acc_coeff[i] = le_i16(&b[6 + 2 * i]);
    c.gyro_origin[i] = le_i16(&b[12 + 2 * i]);
    c.gyro_coeff[i] = le_i16(&b[18 + 2 * i]);
    if (c.acc_coeff[i] == c.acc_origin[i] || c.gyro_coeff[i] == c.gyro_origin[i]) return ParseError::bad_value;
  }
  cal = c;
  return ParseError::none;
}

ParseError decode_imu_cal_reply(std::span<const std::uint8_t> r, ImuFactoryCal& cal) noexcept {
  if (r.empty() || r[0] != kSubcommandReplyId) return ParseError::wrong_report_id;
  if (r.size() < 20 + kImuCalSize) return ParseError::too_short;
  const std::uint32_t address = static_cast<std::uint32_t>(r[15]) | (static_cast<std::uint32_t>(r[16]) << 8) |
                                (static_cast<std::uint32_t>(r[17]) << 16) | (static_cast<std::uint32_t>(r[18]) << 24);
  // ACK byte has bit 7 set for a reply with data; 0x10 = SPI flash read.
  if ((r[13] & 0x80) == 0 || r[14] != 0x10 || address != kFactoryImuCalAddress || r[19] != kImuCalSize) {
    return ParseError::bad_value;
  }
  return decode_imu_cal(r.subspan(20, kImuCalSize), cal);
}

JoyconParser::JoyconParser(Side side, const ImuFactoryCal& cal) noexcept : side_(side) {
  for (int i = 0; i < 3; ++i) {
    const auto idx = static_cast<std::size_t>(i);
    acc_k_[i] = 4.0f * kStandardGravity / static_cast<float>(cal.acc_coeff[idx] - cal.acc_origin[idx]);
    gyr_k_[i] = glm::radians(936.0f) / static_cast<float>(cal.gyro_coeff[idx] - cal.gyro_origin[idx]);
    gyr_origin_[i] = static_cast<float>(cal.gyro_origin[idx]);
  }
  if (side_ == Side::right) mirror_ = glm::vec3(1.0f, -1.0f, -1.0f);
}

void JoyconParser::reset() noexcept {
  timer_.reset();
  last_timer_ = 0;
  frame_ = 0;
  started_ = false;
  stats_ = {};
}

ParseError JoyconParser::parse(std::span<const std::uint8_t> report, ParsedReport& out) noexcept {
  out.count = 0;
  out.input = {};
  ParseError error = ParseError::none;
  if (report.empty()) {
    error = ParseError::too_short;
  } else if (report[0] != kFullReportId) {
    error = ParseError::wrong_report_id;
  } else if (report.size() < kFullReportSize) {
    error = ParseError::too_short;
  } else if (report.size() > kMaxReportSize) {
    error = ParseError::too_long;
  }
  if (error != ParseError::none) {
    ++stats_.rejected;
    return error;
  }
  ++stats_.reports;

  const std::uint8_t timer = report[1];
  if (!started_) {
    frame_ = std::uint64_t{3} * timer;
  } else {
    const std::int64_t step = timer_.peek(timer) - last_timer_;
    if (step <= 0) {  // the same report again (or a timer that went back): nothing new
      stats_.duplicates += kFramesPerReport;
      return ParseError::none;
    }
    // About 3 counts per report; 2 and 4 are jitter of one report, 6 means one was lost.
    const auto reports = static_cast<std::uint64_t>((step + 1) / 3 > 0 ? (step + 1) / 3 : 1);
    stats_.lost += kFramesPerReport * (reports - 1);
    frame_ += kFramesPerReport * (reports - 1);
  }
  started_ = true;
  last_timer_ = timer_.update(timer);

  for (std::size_t k = 0; k < kFramesPerReport; ++k) {
    const std::uint8_t* p = report.data() + kImuOffset + k * kFrameSize;
    const glm::vec3 acc(le_i16(p), le_i16(p + 2), le_i16(p + 4));
    const glm::vec3 gyr(le_i16(p + 6), le_i16(p + 8), le_i16(p + 10));
    ImuSample& s = out.samples[out.count++];
    s.seq = frame_;
    s.t_ns = static_cast<std::int64_t>(frame_) * kFramePeriodNs;
    s.acc_mps2 = acc * acc_k_ * mirror_;
    s.gyr_radps = (gyr - gyr_origin_) * gyr_k_ * mirror_;
    s.mag_uT = glm::vec3(0.0f);
    s.has_mag = false;
    ++frame_;
  }
  stats_.samples += out.count;

  InputState& in = out.input;
  in.buttons = static_cast<std::uint32_t>(report[3]) | (static_cast<std::uint32_t>(report[4]) << 8) |
               (static_cast<std::uint32_t>(report[5]) << 16);
  const std::uint8_t* stick = report.data() + (side_ == Side::left ? 6 : 9);
  in.axes[0] = stick_axis(stick[0] | ((stick[1] & 0x0f) << 8));
  in.axes[1] = stick_axis((stick[1] >> 4) | (stick[2] << 4));
  const int level = report[2] >> 5;
  in.battery = level <= 4 ? static_cast<float>(level) / 4.0f : -1.0f;
  in.valid = true;
  return ParseError::none;
}

}  // namespace proprio::drivers::nintendo
